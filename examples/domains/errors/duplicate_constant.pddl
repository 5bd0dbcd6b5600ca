; The constant 'table' is declared twice.
(define (domain blocks)
  (:types block location - place)
  (:constants table - location floor table - place)
  (:predicates (on ?b - block ?p - place)))
