; Figure 1:i of the paper. The paper's goal is ((a on c) and (u.x on r.y)):
; block a on c and some u block on some place of table r. A PDDL goal is
; ground, so this problem picks u2 on r1, the plan the paper starts from:
; (move a b c) in parallel with (move u2 t5 r1).
(define (problem figure1)
  (:domain blocks)
  (:objects a b c d u1 u2 - block
            t1 t2 t3 t4 t5 r1 r2 r3 - location)
  (:init (on b t1) (on a b) (on c t2) (on d t3) (on u1 t4) (on u2 t5)
         (clear a) (clear c) (clear d) (clear u1) (clear u2)
         (clear r1) (clear r2) (clear r3))
  (:goal (and (on a c) (on u2 r1))))
