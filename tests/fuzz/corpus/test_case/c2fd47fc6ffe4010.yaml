# relay with on_point 0.5, off_point -0.5 on sin(2 pi t): it switches on when the sine
# reaches 0.5 (t = 1/12) and stays on through the zero crossing at t = 0.5 until the
# sine falls to -0.5 (t = 7/12), then stays off until t = 1 + 1/12.
version: 1
description: relay switches with hysteresis on a sine
sim: { dt: 0.001, stop: 2 }
blocks:
  - id: wave
    kind: sine
  - id: rl
    kind: relay
    params: { on_point: 0.5, off_point: -0.5, on_value: 1, off_value: 0 }
connections:
  - wave.y -> rl.u
expect:
  - { signal: rl.y, at: 0, value: 0 }
  - { signal: rl.y, at: 0.08, value: 0 }
  - { signal: rl.connections, at: 0.09, value: 1 }
  - { signal: rl.y, at: 0.5, value: 1 }                    # sin = 0: still on
  - { signal: rl.y, at: 0.58, value: 1 }
  - { signal: rl.y, at: 0.59, value: 0 }
  - { signal: rl.y, at: 1.0, value: 0 }                    # sin = 0: still off
  - { signal: rl.y, at: 1.1, value: 1 }
  - { signal: rl.y, min: 0, amx: 1 }
