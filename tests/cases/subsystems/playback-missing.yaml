# A subsystem whose from_file names a file that is not beside it.
version: 1
outports: { y: 1 }
blocks:
  - { id: src, kind: from_file, params: { file: data/gone.csv } }
connections:
  - src.y -> out.y
