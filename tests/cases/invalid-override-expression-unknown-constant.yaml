# `--set law.NAME` sets a parameter, or else an entry of `constants`: a name that is
# neither is refused on the command line, listing both.
# set: law.kq=5
# expect: --set law.kq=5 `law` (kind `expression`) has no parameter `kq`
# expect-note: also sets `constants.NAME`; its constants: `kp` or `kd`
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: e, kind: constant, params: { value: 1 } }
  - id: law
    kind: expression
    params:
      inputs: { e: 1 }
      constants: { kp: 4, kd: 1 }
      outputs: { u: "kp*e - kd" }
connections:
  - e.y -> law.e
