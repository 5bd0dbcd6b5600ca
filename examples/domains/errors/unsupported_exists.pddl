; Existential quantification in an action precondition is refused (only a goal may say exists).
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place) (clear ?p - place))
  (:action move
    :parameters (?b - block ?to - place)
    :precondition (and (clear ?b) (exists (?from - place) (on ?b ?from)))
    :effect (on ?b ?to))
)
