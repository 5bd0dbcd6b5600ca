; A second parent closes a cycle: 'vehicle', below 'machine', is declared
; again below 'van', which is below 'vehicle'.
(define (domain cycle)
  (:types van - vehicle
          vehicle - machine
          vehicle - van))
