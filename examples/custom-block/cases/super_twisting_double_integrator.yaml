# super_twisting on the model it is designed for (eq. 33 with k1 = 2, k2 = 3, k3 = 4):
# x1' = x2, x2' = -2 x1 - 3 x2 + 4 ū + d, a disturbance d = 0.5 t that ramps without
# bound and is not estimated (d_hat = 0), the reference at zero. The super-twisting
# integral v takes the ramp over, so S = 5 x1 + x2 reaches the boundary layer in finite
# time and stays there; on S = 0, x1 decays as exp(-5 t). An adaptive first-order law
# would lag the ramp. Run with this crate's CLI:
#   cargo run --manifest-path examples/custom-block/Cargo.toml -- test examples/custom-block/cases/*.yaml
version: 1
description: super_twisting holds S = 0 on a double integrator against a ramp disturbance
sim: { dt: 0.0005, stop: 8, solver: rk4 }
blocks:
  - id: plant                     # x' = A x + B [ū, d], y = x
    kind: state_space
    params: { A: [[0, 1], [-2, -3]], B: [[0, 0], [4, 1]], C: [[1, 0], [0, 1]], D: [[0, 0], [0, 0]], x0: [1, 0] }
  - { id: d, kind: ramp, params: { slope: 0.5 } }
  - { id: zero, kind: constant, params: { value: 0 } }
  - { id: u, kind: mux, params: { widths: [1, 1] } }
  - id: st
    kind: super_twisting
    params: { k1: 2, k2: 3, k3: 4, c1: 5, alpha: 3, beta: 4, ks: 1, phi: 0.001 }
connections:
  - plant.y[0] -> st.x1
  - plant.y[1] -> st.x2
  - zero.y -> st.z1, st.z2, st.z1_dot, st.z2_dot, st.xi1, st.xi2, st.xi1_dot, st.xi2_dot, st.d_hat
  - st.u_bar -> u.u1
  - d.y -> u.u2
  - u.y -> plant.u
expect:
  - name: S settles in the boundary layer at 0.5 phi / beta = 1.25e-4 (v' = -beta S/phi = -d')
    signal: st.S
    from: 3
    min: 1.2e-4
    max: 1.3e-4
  - name: v has taken the ramp over (v = -d = -4 at 8 s; S = 0.5 phi / beta in the layer)
    signal: st.v
    at: 8
    value: -4.0
    tol: 0.01
  - name: x1 decays on the surface to S / c1 = 2.5e-5
    signal: plant.y[0]
    from: 6
    min: 2.4e-5
    max: 2.6e-5
