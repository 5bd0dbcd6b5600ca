; Numeric fluents are refused, with or without a requirement.
(define (domain counting)
  (:requirements :strips)
  (:predicates (done))
  (:functions (total-cost)))
