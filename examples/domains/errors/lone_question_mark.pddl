; A '?' with no name after it: '(clear?)' is the name 'clear' and a '?'
; that names no variable.
(define (domain blocks)
  (:predicates (clear ?x))
  (:action wipe
    :parameters (?x)
    :precondition (clear?)
    :effect (clear ?x)))
