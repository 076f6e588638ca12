# transfer_function (s + 2)/(s + 1) = 1 + 1/(s + 1) has direct feedthrough (b0 = 1):
# its unit step response is y = 2 - exp(-t), already 1 at t = 0 (the state is still
# zero, the input passes straight through).
version: 1
description: transfer_function with feedthrough, (s+2)/(s+1) step response 2 - exp(-t)
sim: { dt: 0.001, stop: 3 }
blocks:
  - id: u
    kind: step
    params: { time: 0 }
  - id: tf
    kind: transfer_function
    params: { num: [1, 2], den: [1, 1] }
connections:
  - u.y -> tf.u
expect:
  - { signal: tf.y, at: 0, value: 1, tol: 1e-12 }                     # b0 u
  - { signal: tf.y, at: 1, value: 1.6321205588285577, tol: 1e-9 }     # 2 - e^-1
  - { signal: tf.y, at: 3, value: 1.9502129316321362, tol: 1e-9 }      # 2 - e^-3
  - { signal: tf.y, min: 1, max: 2 }
