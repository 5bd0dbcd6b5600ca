; Paint the box, any colour.
(define (problem box) (:domain paint)
  (:objects box - thing red blue - colour)
  (:init (have-brush))
  (:goal (painted box)))
