; ?z is not a parameter of the action.
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place) (clear ?p - place))
  (:action move
    :parameters (?b - block ?from - place ?to - place)
    :precondition (and (on ?b ?from) (clear ?b) (clear ?z))
    :effect (and (on ?b ?to) (not (on ?b ?from))))
)
