# One id four times: an entry without a kind defines nothing, so the second entry is
# the first definition, and the third and fourth are its duplicates (their notes, naming
# it, are checked by the parse pass's tests).
# expect: 10:5 block `c` has no `kind`
# expect: 12:11 duplicate block id `c`
# expect: 13:11 duplicate block id `c`
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
  - { id: c, kind: constant }
  - { id: c, kind: step }
  - { id: c, kind: step }
