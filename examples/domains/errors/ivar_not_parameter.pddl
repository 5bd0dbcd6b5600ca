; ?dish is declared an Ivar but is not a parameter of 'ask'.
(define (domain dinner)
  (:requirements :typing :equality)
  (:types person food)
  (:constants fondue - food)
  (:predicates (likes ?p - person ?f - food) (can-ask ?p - person))
  (:action ask
    :parameters (?p - person ?thing - food)
    :ivars (?dish)
    :precondition (can-ask ?p)
    :effect (likes ?p ?thing)))
