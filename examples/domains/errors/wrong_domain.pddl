; The problem is for another domain.
; Read with ../blocks/domain.pddl.
(define (problem broken)
  (:domain logistics)
  (:objects a b - block t1 t2 - location)
  (:init (on a t1) (on b t2))
  (:goal (on a b)))
