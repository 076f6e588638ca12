# A misspelt top-level section.
# expect: 9:1 unknown key `conections` in a diagram
# expect-note: did you mean `connections`?
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
conections: []
