; A parameter of type 'blok', which is not declared.
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place) (clear ?p - place))
  (:action move
    :parameters (?b - blok ?from - place ?to - place)
    :precondition (and (on ?b ?from) (clear ?b) (clear ?to))
    :effect (and (on ?b ?to) (not (on ?b ?from))))
)
