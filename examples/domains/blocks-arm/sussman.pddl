; The Sussman anomaly with an arm: c is on a, and the goal asks for a on b on
; c.
(define (problem sussman-arm)
  (:domain blocks-arm)
  (:objects a b c - block)
  (:init (on-table a) (on c a) (on-table b)
         (clear c) (clear b) (arm-empty))
  (:goal (and (on a b) (on b c))))
