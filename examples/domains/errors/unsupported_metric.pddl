; Plan metrics are refused.
; Read with ../blocks/domain.pddl.
(define (problem broken)
  (:domain blocks)
  (:objects a b - block t1 t2 - location)
  (:init (on a t1) (on b t2) (clear a) (clear b))
  (:goal (on a b))
  (:metric minimize (total-cost)))
