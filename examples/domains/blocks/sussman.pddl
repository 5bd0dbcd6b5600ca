; The Sussman anomaly: c is on a, and the goal asks for a on b on c, so
; neither subgoal can be achieved first and left alone.
(define (problem sussman)
  (:domain blocks)
  (:objects a b c - block t1 t2 t3 - location)
  (:init (on a t1) (on c a) (on b t2)
         (clear c) (clear b) (clear t3))
  (:goal (and (on a b) (on b c))))
