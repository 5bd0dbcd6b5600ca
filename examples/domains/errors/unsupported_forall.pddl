; Universal quantification is refused.
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block location - place)
  (:predicates (on ?b - block ?p - place) (clear ?p - place))
  (:action clear-all
    :parameters ()
    :precondition (forall (?p - place) (clear ?p))
    :effect ())
)
