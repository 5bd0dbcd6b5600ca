; Written as some IPC domains are, with no space between a name and the
; variable after it: (aircraft?a). '?' cannot occur inside a name, so each
; such word is a name followed by a variable, and '?a?from' is two variables.
(define (domain spacing)
  (:requirements :strips)
  (:predicates (aircraft?a) (place?p) (at?a?p) (linked?p?q))
  (:action taxi
    :parameters (?a?from ?to)
    :precondition (and (aircraft?a) (place?from) (place?to) (at?a?from) (linked?from?to))
    :effect (and (at?a?to) (not(at?a?from)))))
