; Each type is declared below the other.
(define (domain cycle)
  (:types block - place
          place - block))
