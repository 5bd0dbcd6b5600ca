; One depot with two pallets, one distributor, a hoist at each, a truck at
; the depot. Two crates stand in one stack at the depot; the bottom one must
; go to the distributor, so the top one is set aside first.
(define (problem two-crates) (:domain depot)
  (:objects depot0 - depot
            shop0 - distributor
            depot0-pallet depot0-spare shop0-pallet - pallet
            depot0-hoist shop0-hoist - hoist
            lorry - truck
            crate0 crate1 - crate)
  (:init (at depot0-pallet depot0) (at depot0-spare depot0) (at shop0-pallet shop0)
         (at depot0-hoist depot0) (available depot0-hoist)
         (at shop0-hoist shop0) (available shop0-hoist)
         (at lorry depot0)
         (at crate0 depot0) (on crate0 depot0-pallet)
         (at crate1 depot0) (on crate1 crate0) (clear crate1)
         (clear depot0-spare) (clear shop0-pallet))
  (:goal (and (on crate0 shop0-pallet) (on crate1 depot0-spare))))
