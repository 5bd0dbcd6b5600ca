; 'a' is declared twice.
; Read with ../blocks/domain.pddl.
(define (problem broken)
  (:domain blocks)
  (:objects a b - block t1 t2 - location
            a - block)
  (:init (on a t1) (on b t2))
  (:goal (on a b)))
