# A file with no header and no samples.
# expect: 8:21 tests/cases/data/empty.csv`: the file is empty
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - id: src
    kind: from_file
    params: { file: data/empty.csv }
