; Logistics, the project's own formulation (after the planning competitions'
; logistics world): packages travel between the locations of cities, by
; truck inside a city and by airplane between airports. Every vehicle can
; move at the same time as the others, so a plan has parallel branches and
; `ipem run --effectors N` (or bench/repair_latency, with 2 to 4 effectors)
; executes several actions at once.
(define (domain logistics)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types truck airplane - vehicle
          package vehicle - thing
          airport - location
          city)
  (:predicates
    (at ?x - thing ?l - location)       ; ?x is at ?l (a package not in a vehicle)
    (in ?p - package ?v - vehicle)      ; ?p is inside ?v
    (in-city ?l - location ?c - city))  ; ?l belongs to ?c (never changes)

  (:action load
    :parameters (?p - package ?v - vehicle ?l - location)
    :precondition (and (at ?v ?l) (at ?p ?l))
    :effect (and (in ?p ?v) (not (at ?p ?l))))

  (:action unload
    :parameters (?p - package ?v - vehicle ?l - location)
    :precondition (and (at ?v ?l) (in ?p ?v))
    :effect (and (at ?p ?l) (not (in ?p ?v))))

  ; A truck stays inside its city.
  (:action drive
    :parameters (?t - truck ?from - location ?to - location ?c - city)
    :precondition (and (at ?t ?from) (in-city ?from ?c) (in-city ?to ?c)
                       (not (= ?from ?to)))
    :effect (and (at ?t ?to) (not (at ?t ?from))))

  ; An airplane flies between airports, in any city.
  (:action fly
    :parameters (?a - airplane ?from - airport ?to - airport)
    :precondition (and (at ?a ?from) (not (= ?from ?to)))
    :effect (and (at ?a ?to) (not (at ?a ?from)))))
