; Figure 1:ii: the world after the baby moved d from t3 to r1 before any
; step of the plan ran. r1 is taken, so u2 must go to another place of r.
(define (problem figure1-baby)
  (:domain blocks)
  (:objects a b c d u1 u2 - block
            t1 t2 t3 t4 t5 r1 r2 r3 - location)
  (:init (on b t1) (on a b) (on c t2) (on d r1) (on u1 t4) (on u2 t5)
         (clear a) (clear c) (clear d) (clear u1) (clear u2)
         (clear t3) (clear r2) (clear r3))
  (:goal (and (on a c) (on u2 r2))))
