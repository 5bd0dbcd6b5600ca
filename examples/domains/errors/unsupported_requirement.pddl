; Durative actions are outside the supported language.
(define (domain timed)
  (:requirements :strips :durative-actions)
  (:predicates (done)))
