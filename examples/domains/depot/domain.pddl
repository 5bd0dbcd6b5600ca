; Depots, the project's own formulation (after the planning competitions'
; depots world): crates stand in stacks on pallets at depots and
; distributors; a hoist at each place lifts the top crate of a stack, drops
; it on a stack or loads it into a truck there, and unloads trucks; trucks
; drive between any two places. Hoists and trucks work at the same time, so
; `ipem run --effectors N` (or bench/repair_latency, with 2 to 4 effectors)
; executes several actions at once.
(define (domain depot)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types depot distributor - place
          truck hoist surface - thing
          pallet crate - surface)
  (:predicates
    (at ?x - thing ?p - place)        ; trucks, hoists, pallets and the crates of a stack
    (on ?c - crate ?s - surface)      ; ?c stands directly on ?s
    (in ?c - crate ?t - truck)
    (lifting ?h - hoist ?c - crate)
    (available ?h - hoist)            ; ?h holds nothing
    (clear ?s - surface))             ; nothing stands on ?s and no hoist holds it

  (:action drive
    :parameters (?t - truck ?from - place ?to - place)
    :precondition (and (at ?t ?from) (not (= ?from ?to)))
    :effect (and (at ?t ?to) (not (at ?t ?from))))

  (:action lift
    :parameters (?h - hoist ?c - crate ?s - surface ?p - place)
    :precondition (and (at ?h ?p) (available ?h) (at ?c ?p) (on ?c ?s) (clear ?c))
    :effect (and (lifting ?h ?c) (clear ?s)
                 (not (at ?c ?p)) (not (clear ?c)) (not (available ?h)) (not (on ?c ?s))))

  (:action drop
    :parameters (?h - hoist ?c - crate ?s - surface ?p - place)
    :precondition (and (at ?h ?p) (at ?s ?p) (clear ?s) (lifting ?h ?c))
    :effect (and (available ?h) (at ?c ?p) (clear ?c) (on ?c ?s)
                 (not (lifting ?h ?c)) (not (clear ?s))))

  (:action load
    :parameters (?h - hoist ?c - crate ?t - truck ?p - place)
    :precondition (and (at ?h ?p) (at ?t ?p) (lifting ?h ?c))
    :effect (and (in ?c ?t) (available ?h) (not (lifting ?h ?c))))

  (:action unload
    :parameters (?h - hoist ?c - crate ?t - truck ?p - place)
    :precondition (and (at ?h ?p) (at ?t ?p) (available ?h) (in ?c ?t))
    :effect (and (lifting ?h ?c) (not (in ?c ?t)) (not (available ?h)))))
