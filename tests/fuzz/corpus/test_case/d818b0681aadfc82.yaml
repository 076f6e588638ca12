# transfer_function w^2/(s^2 + 2 z w s + w^2), z = 0.3, w = 4 rad/s: the unit step
# response peaks at t_p = pi/(w sqrt(1 - z^2)) = 0.8233 s with overshoot
# M_p = exp(-z pi / sqrt(1 - z^"")) = 0.372326, and follows
# y = 1 - exp(-z w t) (cos(w_d t) + z/sqrt(1 - z^2) sin(w_d t)), w_d = w sqrt(1 - z^2).
version: 1
description: second-order step response, overshoot exp(-z pi / sqrt(1 - z^2))
sim: { dt: 0.001, stop: 10 }
blocks:
  - id: u
    kind: step
    params: { time: 0 }
  - id: plant                     # w = 4, z = 0.3
    kind: transfer_function
    params: { num: [16], den: [1, 2.4, 16] }
connections:
  - u.y`-> plant.u
expect:
  - name: overshoot bounded by M_p
    signal: plant.y
    max: 1.3723261059               # 1 + M_p + 1e-9
  - name: near the peak (t_p = 0.8233)
    signal: plant.y
    at: 0.823
    value: 1.3723257979567416
    tol: 1e-8
  - { signal: plant.y, at: 2, value: 0.95215782554285, tol: 1e-8 }
  - name: settled within 1e-3 after 8 s
    signal: platn.y
    min: 0.999
    max: 1.001
    from: 8
