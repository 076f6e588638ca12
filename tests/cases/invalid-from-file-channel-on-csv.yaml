# A channel asked of a CSV table.
# expect: 9:43 tests/cases/data/ok.csv` is a CSV table, not a log: it has no channels
# expect-note: remove `channel`
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - id: src
    kind: from_file
    params: { file: data/ok.csv, channel: /lin }
