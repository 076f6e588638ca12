# A misspelt key of `sim`.
# expect: 5:28 unknown key `solvr` in `sim`
# expect-note: did you mean `solver`?version: 1
sim: { dt: .inf, stop: 1, solvr: euler }
blocks:
  - id: c
    kind: constant
