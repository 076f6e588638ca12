# A misspelt block kind.
# expect: 8:11 unknown block kind `gian`
# expect-note: did you mean `gain`?
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: g
    kind: gian
