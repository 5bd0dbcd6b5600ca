; The first action lacks its closing ')': the reader names the section that
; swallowed the next one.
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place) (clear ?p - place))
  (:action move
    :parameters (?b - block ?from - place ?to - place)
    :precondition (and (on ?b ?from) (clear ?b) (clear ?to))
    :effect (and (on ?b ?to) (clear ?from) (not (on ?b ?from)) (not (clear ?to)))
  (:action move-back
    :parameters (?b - block ?from - place ?to - place)
    :precondition (and (on ?b ?to) (clear ?b) (clear ?from))
    :effect (and (on ?b ?from) (clear ?to) (not (on ?b ?to)) (not (clear ?from))))
)
