# A cell that is not a number: its line and column.
# expect: 8:21 tests/cases/data/not-a-number.csv`: line 3, column `b`: `x` is not a number
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
#%% file data/not-a-number.csv
  - id: src
    kind: from_file
    params: { file: data/not-a-number.csv }

#%% file data/not-a-number.csv
t,a,b
0,0,1
0.1,1,x
