; Three blocks on the table, one arm: put a on b. Small enough to write its
; plan by hand (pick-up a, stack a b), which the repair tests do before a
; block is dropped on a.
(define (problem stack-two)
  (:domain blocks-arm)
  (:objects a b c - block)
  (:init (on-table a) (on-table b) (on-table c)
         (clear a) (clear b) (clear c) (arm-empty))
  (:goal (on a b)))
