# A stray `: ` after a plain scalar.
# expect: 7:19 id syntax error: mapping values are not allowed
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
	  - id: c
	  - id: c
    kind: constant: 1e308
