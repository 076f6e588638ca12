# A flow mapping never closed: the error should say where the `{` opened.
# expect: 6:7 YAML syntax error: did not find expected ',' or '}'
# expect-note: line 5
version: 1
sim: { dt: 0.001, stop: 1
blocks:
  - id: c
    kind: constant
