# No `sim` section.
# expect: 4:1 missing `sim` section
# expect-note: add `sim: { dt:
version: 1
blocks:
  - id: c
    kind: constant
