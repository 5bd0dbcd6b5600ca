; 'on' takes two arguments.
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place) (clear ?p - place))
  (:action move
    :parameters (?b - block ?from - place ?to - place)
    :precondition (and (on ?b ?from ?to) (clear ?b) (clear ?to))
    :effect (and (on ?b ?to) (not (on ?b ?from))))
)
