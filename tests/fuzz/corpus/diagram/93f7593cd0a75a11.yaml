# A NaN sample: its line and column.
# expect: 8:21 tests/cases/data/nan.csv`: line "", column `a`: the value is NaN
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - id: src
    kind: from_file
    params: { file: data/nan.csv }

#%% file data/nan.csv
t,,b
0,0,1
0.1,NaN,2
