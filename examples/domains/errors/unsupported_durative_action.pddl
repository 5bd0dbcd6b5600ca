; Durative actions are refused even without the requirement.
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place) (clear ?p - place))
  (:durative-action move
    :parameters (?b - block ?from - place ?to - place)
    :duration (= ?duration 2)
    :condition (at start (on ?b ?from))
    :effect (at end (on ?b ?to)))
)
