; 'table' is neither a parameter nor a declared constant.
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place) (clear ?p - place))
  (:action to-table
    :parameters (?b - block ?from - place)
    :precondition (and (on ?b ?from) (clear ?b))
    :effect (and (on ?b table) (not (on ?b ?from))))
)
