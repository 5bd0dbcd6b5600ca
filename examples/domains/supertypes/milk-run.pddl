; Only van1 can take the milk to the shop: truck1 is no refrigerated thing
; and store1 no vehicle, so the plan drives the van to the farm and back.
(define (problem MilkRun)
  (:domain ColdChain)
  (:objects
    van1 - Van
    truck1 - Truck
    store1 - ColdStore
    farm shop - Place
    milk - Goods)
  (:init
    (at van1 shop) (at truck1 farm)
    (road farm shop) (road shop farm)
    (waiting milk farm))
  (:goal (delivered milk shop)))
