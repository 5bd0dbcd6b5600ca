; The blocks world of Figure 1 of Ambros-Ingerson & Steel (1988): blocks
; stand on other blocks or on indexed places of two tables (t1..t5 and
; r1..r3 in the problems). One TWEAK-style action moves a clear block onto
; a clear block or a free place.
(define (domain blocks)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types block location - place)
  (:predicates
    (on ?b - block ?p - place)   ; ?b stands directly on ?p
    (clear ?p - place))          ; nothing stands on ?p

  (:action move
    :parameters (?b - block ?from - place ?to - place)
    :precondition (and (on ?b ?from) (clear ?b) (clear ?to)
                       (not (= ?b ?to)) (not (= ?from ?to)))
    :effect (and (on ?b ?to) (clear ?from)
                 (not (on ?b ?from)) (not (clear ?to)))))
