; The blocks world with one arm, in the formulation of the planning
; competitions (IPC 2000, track 1): blocks stand on one unbounded table or on
; each other, and an arm picks up, puts down, stacks and unstacks one block
; at a time. Unlike examples/domains/blocks (the paper's indexed places), its
; ground actions grow with the square of the blocks, not their cube, which is
; what lets bench/repair_latency generate problems of 50 blocks.
(define (domain blocks-arm)
  (:requirements :strips :typing)
  (:types block)
  (:predicates
    (on ?x - block ?y - block)  ; ?x stands directly on ?y
    (on-table ?x - block)       ; ?x stands on the table
    (clear ?x - block)          ; nothing stands on ?x and the arm does not hold it
    (arm-empty)
    (holding ?x - block))

  (:action pick-up
    :parameters (?x - block)
    :precondition (and (clear ?x) (on-table ?x) (arm-empty))
    :effect (and (holding ?x)
                 (not (on-table ?x)) (not (clear ?x)) (not (arm-empty))))

  (:action put-down
    :parameters (?x - block)
    :precondition (holding ?x)
    :effect (and (on-table ?x) (clear ?x) (arm-empty)
                 (not (holding ?x))))

  (:action stack
    :parameters (?x - block ?y - block)
    :precondition (and (holding ?x) (clear ?y))
    :effect (and (on ?x ?y) (clear ?x) (arm-empty)
                 (not (holding ?x)) (not (clear ?y))))

  (:action unstack
    :parameters (?x - block ?y - block)
    :precondition (and (on ?x ?y) (clear ?x) (arm-empty))
    :effect (and (holding ?x) (clear ?y)
                 (not (on ?x ?y)) (not (clear ?x)) (not (arm-empty)))))
