# A subsystem file that does not exist.
# expect: 9:11 cannot read subsystem file `subsystems/no-such-file.yaml`
# expect-note: relative to the file that includes the subsystem
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: ctl
    kind: subsystem
    file: subsystems/no-such-file.yaml
