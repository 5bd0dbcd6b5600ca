; Rooms joined by doors, some of them locked. Every problem here has no
; plan, so that a planner must prove it: nothing gives the key, and no
; action paints a room.
(define (domain vault)
  (:requirements :strips :typing)
  (:types room)
  (:predicates
    (at ?r - room)
    (door ?from - room ?to - room)
    (locked-door ?from - room ?to - room)
    (have-key)
    (painted ?r - room))

  (:action walk
    :parameters (?from - room ?to - room)
    :precondition (and (at ?from) (door ?from ?to))
    :effect (and (at ?to) (not (at ?from))))

  ; The only way through a locked door; (have-key) is added by no action.
  (:action unlock-and-walk
    :parameters (?from - room ?to - room)
    :precondition (and (at ?from) (locked-door ?from ?to) (have-key))
    :effect (and (at ?to) (not (at ?from)))))
