; ':axioms' is not a section of PDDL or HDDL.
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place) (clear ?p - place))
  (:axioms (clear table))
)
