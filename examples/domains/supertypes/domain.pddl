; Types form a DAG. 'Van' is declared twice, below 'Vehicle' and below
; 'Refrigerated' (IPC 2020's UM-Translog declares Regular_Truck below
; Regular_Vehicle and below Truck the same way), so a van is both: it may
; drive, as every vehicle, and carry chilled goods, as every refrigerated
; thing. A truck only drives; a cold store is refrigerated but no vehicle.
(define (domain ColdChain)
  (:requirements :strips :typing)
  (:types
    Vehicle Refrigerated Place Goods - object
    Van - Vehicle
    Truck - Vehicle
    Van - Refrigerated
    ColdStore - Refrigerated)
  (:predicates
    (at ?v - Vehicle ?p - Place)
    (road ?a ?b - Place)
    (waiting ?g - Goods ?p - Place)
    (chilled ?r - Refrigerated ?g - Goods)
    (delivered ?g - Goods ?p - Place))
  (:action drive
    :parameters (?v - Vehicle ?a ?b - Place)
    :precondition (and (at ?v ?a) (road ?a ?b))
    :effect (and (not (at ?v ?a)) (at ?v ?b)))
  (:action load-chilled
    :parameters (?v - Van ?g - Goods ?p - Place)
    :precondition (and (at ?v ?p) (waiting ?g ?p))
    :effect (and (not (waiting ?g ?p)) (chilled ?v ?g)))
  (:action unload-chilled
    :parameters (?v - Van ?g - Goods ?p - Place)
    :precondition (and (at ?v ?p) (chilled ?v ?g))
    :effect (and (not (chilled ?v ?g)) (delivered ?g ?p))))
