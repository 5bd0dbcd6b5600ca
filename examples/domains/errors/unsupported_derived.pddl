; Derived predicates are refused.
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place) (clear ?p - place))
  (:derived (free ?p - place) (clear ?p))
)
