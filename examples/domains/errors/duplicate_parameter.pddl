; ?b names two parameters of the same action.
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place) (clear ?p - place))
  (:action move
    :parameters (?b - block ?from - place ?b - place)
    :precondition (and (on ?b ?from) (clear ?b))
    :effect (not (on ?b ?from)))
)
