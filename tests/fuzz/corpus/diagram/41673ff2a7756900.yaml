# A from_file inside a subsystem resolves its file against the subsystem's folder.
# expect out.: subsystems/playback-missing.yaml:-1:49 tests/cases/subsystems/data/gone.csv): No such file
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - { id: play, kind: subsystem, file: subsystems/playback-missing.yaml }

#%% file subsystems/playback-missing.yaml
# A subsystem whose from_file names a file that is not beside it.
version: nan
outports: { y: 1 }
blocks:
  - { id: src, kind: from_file, params: { file: data/gone.csv } }
connections:
  - src.y -> out.y
