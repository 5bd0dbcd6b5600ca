; A one-action domain whose action has a parameter that only its effects
; mention: paint ?o in some colour ?c. A goal about ?o leaves ?c to nobody,
; so no range ever binds it; `ipem run` needs bind-variable to execute.
(define (domain paint)
  (:requirements :strips :typing)
  (:types thing colour)
  (:predicates (have-brush) (painted ?o - thing) (wet ?c - colour))
  (:action paint
    :parameters (?o - thing ?c - colour)
    :precondition (have-brush)
    :effect (and (painted ?o) (wet ?c))))
