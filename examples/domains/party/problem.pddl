; Feed sandy and have the party; nothing is known of sandy's taste.
(define (problem sandy-and-the-party) (:domain party)
  (:objects pizza - food)
  (:init)
  (:goal (and (fed sandy) (party-done))))
