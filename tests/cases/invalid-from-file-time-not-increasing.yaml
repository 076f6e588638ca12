# Times that repeat: the line of the offending sample.
# expect: 8:21 tests/cases/data/not-increasing.csv`: line 4: times must increase strictly: t = 0.1 follows t = 0.1
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - id: src
    kind: from_file
    params: { file: data/not-increasing.csv }
