; A party and a guest whose taste is not known yet, for the tests of what
; execution must not do (tests/scheduler/execution_conflict_test.cc).
; `decide` says what sandy will like but no precondition binds ?f: it
; cannot be executed, and only the world can tell what sandy likes (the
; range from it is then extended to the world's fact, serendipitously).
; `fondue-party` is ground from the start and makes sandy sick of fondue:
; it possibly clobbers the range (likes sandy ?f) that feed relies on, a
; conflict that only possibly codesignates for as long as ?f is unbound.
(define (domain party)
  (:requirements :strips :typing)
  (:types person food)
  (:constants sandy - person fondue - food)
  (:predicates (likes ?p - person ?f - food) (fed ?p - person) (party-done))
  (:action decide :parameters (?p - person ?f - food)
    :precondition (and) :effect (likes ?p ?f))
  (:action feed :parameters (?p - person ?f - food)
    :precondition (likes ?p ?f) :effect (fed ?p))
  (:action fondue-party :parameters ()
    :precondition (and) :effect (and (party-done) (not (likes sandy fondue)))))
