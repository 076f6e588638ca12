# `--set law.kp=...` reaches the expression's constant `kp`; a value that is not a
# number is reported on the command line.
# set: law.kp=fast
# expect: --set law.kp=fast `constants.kp`: must be a number, got `fast`
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: e, kind: constant, params: { value: 1 } }
  - id: law
    kind: expression
    params:
      inputs: { e: 1 }
      constants: { kp: 4 }
      outputs: { u: "kp*e" }
connections:
  - e.y -> law.e
