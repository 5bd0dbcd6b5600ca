; 'clear' is declared twice.
(define (domain blocks)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place)
               (clear ?p - place)
               (clear ?b - block)))
