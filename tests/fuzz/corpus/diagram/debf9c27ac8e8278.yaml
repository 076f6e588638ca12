# `from_file` playing back a CSV beside this file (linear and held) and, inside a
# subsystem, a CSV beside the subsystem's file (subsystems/data/gust.csv).
version: 1
sim: { dt: 0.01, stop: 1.3 }
blocks:
  - { id: lin, kind: from_file, params: { file: from_file.csv } }
  - { id: held, kind: from_file, params: { file: from_file.csv, columns: [b], interpolate: hold } }
  - { id: wind, kind: subsystem, file: subsystems/playback.yaml, params: { k: 2 } }
  - { id: late, kind: from_file, params: { file: from_file.csv, columns: [a], time_offset: 0.2, after: zero } }

#%% file from_file.csv
# Samples at uneven times; the diagram's step is 0.01 s.
t,a,b
0,0,1
0.1,1,-1
0.25,4,2
0.5,-2,0.5
1.0,3,3

#%% file subsystems/playback.yaml
# Plays back data/gust.csv (beside this file) scaled by k.
version: 1
description: gust playback
params: { k: 1.0 }
outports: { y: 1 }
blocks:
  - { id: src, kind: from_file, params: { file: data/gust.csv } }
  - { id: g, kind: gain, params: { k: $k } }
connections:
  - src.y -> g.u
  - .y -> out.y

#%% file subsystems/data/gust.csv
t,gust
0,0
0.5,1
1,0
