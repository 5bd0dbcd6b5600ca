; 'block' is declared twice.
(define (domain blocks)
  (:types block location - place
          block)
  (:predicates (on ?b - block ?p - place)))
