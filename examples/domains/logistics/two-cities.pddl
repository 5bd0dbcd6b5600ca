; Two cities, each with an airport and a post office, a truck in each and
; one airplane. One parcel goes from the post office of one city to that of
; the other (truck, airplane, truck); a letter only crosses town.
(define (problem two-cities) (:domain logistics)
  (:objects north south - city
            north-airport south-airport - airport
            north-office south-office - location
            north-van south-van - truck
            plane - airplane
            parcel letter - package)
  (:init (in-city north-airport north) (in-city north-office north)
         (in-city south-airport south) (in-city south-office south)
         (at north-van north-office) (at south-van south-airport)
         (at plane north-airport)
         (at parcel north-office) (at letter south-airport))
  (:goal (and (at parcel south-office) (at letter south-office))))
