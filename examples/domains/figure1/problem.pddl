; Figure 1:i of the paper (section 4): a on b on t.1, c on t.2, d on t.3,
; u.2 on t.5, the places of table r free. The goal is the paper's
; ((a on c) and (u.x on r.y)): a on c, and some u-block on some place of r.
; u.1 stands on t.4 and cannot be moved in the paper's picture; here it is
; not clear, so move never applies to it and only u.2 can reach r. The
; natural plan is the paper's: (move a b c) in parallel with
; (move u2 t5 r1), or u2 onto another place of r.
(define (problem figure1)
  (:domain figure1)
  (:objects a b c d - block
            u1 u2 - ublock
            t1 t2 t3 t4 t5 - tplace
            r1 r2 r3 - rplace)
  (:init (on b t1) (on a b) (on c t2) (on d t3) (on u1 t4) (on u2 t5)
         (clear a) (clear c) (clear d) (clear u2)
         (clear r1) (clear r2) (clear r3))
  (:goal (and (on a c)
              (exists (?x - ublock ?y - rplace) (on ?x ?y)))))
