; ?thing is listed twice in :ivars.
(define (domain dinner)
  (:requirements :typing :equality)
  (:types person food)
  (:constants fondue - food)
  (:predicates (likes ?p - person ?f - food) (can-ask ?p - person))
  (:action ask
    :parameters (?p - person ?thing - food)
    :ivars (?thing ?thing)
    :precondition (can-ask ?p)
    :effect (likes ?p ?thing)))
