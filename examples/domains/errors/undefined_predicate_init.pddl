; The initial state uses 'onn'.
; Read with ../blocks/domain.pddl.
(define (problem broken)
  (:domain blocks)
  (:objects a b - block t1 t2 - location)
  (:init (on a t1)
    (onn b t2))
  (:goal (on a b)))
