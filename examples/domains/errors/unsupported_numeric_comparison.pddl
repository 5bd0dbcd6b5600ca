; Numeric comparisons are refused.
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place) (clear ?p - place))
  (:action move
    :parameters (?b - block ?from - place ?to - place)
    :precondition (and (on ?b ?from) (> (height ?to) 2))
    :effect (and (on ?b ?to) (not (on ?b ?from))))
)
