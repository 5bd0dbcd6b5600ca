; Only a locked door leads to the vault, and the key is nowhere: the one
; action that reaches the vault has a precondition no action achieves. The
; open doors form a cycle, so walking around never runs out of moves.
(define (problem locked-vault)
  (:domain vault)
  (:objects hall kitchen cellar vault - room)
  (:init (at hall)
         (door hall kitchen) (door kitchen hall)
         (door kitchen cellar) (door cellar hall)
         (locked-door cellar vault))
  (:goal (at vault)))
