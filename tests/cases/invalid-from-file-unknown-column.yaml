# A column the table does not have: what exists, and the nearest name.
# expect: 9:47 tests/cases/data/ok.csv` has no column `bb`; columns: `a` or `b`
# expect-note: did you mean `b`?
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - id: src
    kind: from_file
    params: { file: data/ok.csv, columns: [a, bb] }
