; The blocks world of Figure 1 of Ambros-Ingerson & Steel (1988) with the
; paper's indexed names as types: blocks a b c d and the u-blocks u.1 u.2
; (ublock), the places t.1..t.5 of table t (tplace) and r.1..r.3 of table r
; (rplace). The types let a goal say "some u-block on some place of r",
; the paper's (u.x on r.y). The action is examples/domains/blocks' move.
(define (domain figure1)
  (:requirements :strips :typing :negative-preconditions :equality
                 :existential-preconditions)
  (:types block location - place
          ublock - block
          tplace rplace - location)
  (:predicates
    (on ?b - block ?p - place)   ; ?b stands directly on ?p
    (clear ?p - place))          ; nothing stands on ?p

  (:action move
    :parameters (?b - block ?from - place ?to - place)
    :precondition (and (on ?b ?from) (clear ?b) (clear ?to)
                       (not (= ?b ?to)) (not (= ?from ?to)))
    :effect (and (on ?b ?to) (clear ?from)
                 (not (on ?b ?from)) (not (clear ?to)))))
