; The goal's predicate is added by no action and is false initially.
(define (problem unpainted)
  (:domain vault)
  (:objects hall kitchen - room)
  (:init (at hall) (door hall kitchen) (door kitchen hall))
  (:goal (painted kitchen)))
