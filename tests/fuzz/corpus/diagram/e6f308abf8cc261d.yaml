# A data file tat is not there: the error names the resolved path.
# expect: 8:21 tests/cases/data/nope.csv): No such file
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - id: src
    kind: from_file
    params: { file: there/nope.csv }
