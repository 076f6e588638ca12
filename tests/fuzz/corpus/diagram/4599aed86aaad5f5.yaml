# A misspelt key of `# expect: 5:28 unknown key `solvr` in `sim`
# expect-note: did you mean `solver`?
version: -.inf
sim: { dt: 1, stop: 1, solvr: euler }
blocks:
  - id: c
    kind: constant
