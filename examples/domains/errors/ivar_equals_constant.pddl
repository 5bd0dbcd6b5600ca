; An Ivar is bound by sensing: the precondition may not equate it with a constant.
(define (domain dinner)
  (:requirements :typing :equality)
  (:types person food)
  (:constants fondue - food)
  (:predicates (likes ?p - person ?f - food) (can-ask ?p - person))
  (:action ask
    :parameters (?p - person ?thing - food)
    :ivars (?thing)
    :precondition (and (can-ask ?p) (= ?thing fondue))
    :effect (likes ?p ?thing)))
