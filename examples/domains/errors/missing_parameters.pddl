; The action starts with :precondition; :parameters must come first.
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place) (clear ?p - place))
  (:action move
    :precondition (and (on ?b ?from) (clear ?b) (clear ?to))
    :parameters (?b - block ?from - place ?to - place)
    :effect (and (on ?b ?to) (not (on ?b ?from))))
)
