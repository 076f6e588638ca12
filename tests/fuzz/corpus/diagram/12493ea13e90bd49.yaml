# The paper's closed loop, flown on the helix: Ahmed & Alrasheedi, "Commanded
# Filter-Based Robust Model Reference Adaptive Control for Quadrotor UAV with State
# Estimation Subject to Disturbances", Drones 2025, 9, 181, sections 3-4, Figure 3,
# in the working reading of ERRATA.md (E1-E18, S1-S6, P1-P4, gain table of section 7).
#
# Section 4.1.1 (non-aggressive manoeuvres):
#   expanding, climbing helix x = 0.1 + 0.05 t sin(t/π), y = 0.1 + 0.05 t cos(t/π), z = 0.2 + 0.05 t;
# t_f = 180 s; the vehicle starts on the ground at the origin, at rest.
# All six disturbances of section 4.1.2 act on quad.d (order φ̈, θ̈, ψ̈, ẍ, ÿ, z̈):
# roll Gaussian, pitch uniform, yaw band-limited noise (angular accelerations, S4),
# x harmonic (S1), y step at 10 s (S2), z chirp (S3).
#
# Figure 3: trajectory -> position axes x, y, z (subsystems/position_axis.yaml) ->
# position_to_attitude (eqs. 73-74) -> attitude axes roll, pitch, yaw
# (subsystems/attitude_axis.yaml) -> mixer (eq. 4 inverted) -> quadrotor. Every
# controller and observer uses the HGO estimates (Corollary 2); the position DOs and
# HGOs are fed the realised acceleration (ERRATA E10), the attitude ones the realised
# torques quad.u[1..4].
#
# Run:
#   cargo run --release -p ferrolink-tools -- run diagrams/paper_helix.yaml --out helix.mcap
#   cargo run --release -p ferrolink-tools -- export helix.mcap --csv helix_csv/
# Shorter: --stop 40, or --set sim.stop=40. MRAC adaptation off (ERRATA section 5):
#   --set x.gamma11=0 --set x.gamma22=0 --set x.alpha=0 --set x.beta=0, and the same for
#   y, z, roll, pitch, yaw.
# Measured (seed 0, 180 s): position RMSE x / y / z over t > 20 s
#   0.033 / 0.028 / 0.010 m (MRAC off: 0.019 / 0.006 / 0.006);
# no rotor saturation, no position_to_attitude safeguard active.
version: 1
description: Ahmed & Alrasheedi 2025 quadrotor controller (Figure 3) on the helix, all disturbances
sim: { dt: 0.001, stop: 180, solver: rk4, seed: 0 }
blocks:
  - { id: traj, kind: helix }            # section 4.1.1, paper defaults
  - { id: quad, kind: quadrotor }         # Table 1; x0 = 0: on the ground at the origin
  - { id: mix, kind: mixer }              # omega in [0, 1000] rad/s (S5)
  - { id: power, kind: rotor_forces }     # per-rotor thrust and drag torque, power (for the report)
  - { id: p2a, kind: position_to_attitude }  # eqs. 73-74, safeguards of P4
  - { id: acc, kind: realised_acceleration } # U = (U_p/m) R e3 - g e3 at the measured attitude (E10)
  - { id: psi_des, kind: constant, params: { value: 0 } }   # ψ_des = 0 (P4, S5)
  # Coupling f of eq. 7 (a_φ θ̇ ψ̇ etc.): exactly 0 with Table 1's equal inertias (ERRATA M4);
  # the tiny gyroscopic term J_r/I·θ̇·Ω_r is left to the DOs. Also f = 0 for position.
  - { id: coupling, kind: constant, params: { value: 0 } }
  # Disturbances, section 4.1.2.
  - { id: d_roll, kind: gaussian_disturbance }    # N(0, 1) rad/s², held 1 s (S4)
  - { id: d_pitch, kind: uniform_disturbance }    # U(-0.25, 0.25) rad/s², held 1 s (S4)
  - { id: d_yaw, kind: band_limited_noise }       # power 0.05, Ts = 1 s (S4)
  - { id: d_x, kind: harmonic_disturbance }       # sin(0.1 t) m/s² (S1)
  - { id: d_y, kind: step_disturbance }           # 1 m/s² after t_y = 10 s (S2)
  - { id: d_z, kind: chirp_disturbance }          # 1 + 0.1 sin(chirp 0.1 -> 0.001 Hz) m/s² (S3)
  # Position axes (ERRATA section 7, columns x, y, z).
  - { id: x, kind: subsystem, file: subsystems/position_axis.yaml }
  - id: y
    kind: subsystem
    file: subsystems/position_axis.yaml
    params: { gamma11: 1.0e-3, alpha: 0.01, beta: 0.08, gamma: 15, eta: 30, c1: 2 }  # c1: Table 2 gives 0 (E8/E16)
  - id: z
    kind: subsystem
    file: subsystems/position_axis.yaml
    params: { gamma11: 1.0e-4, alpha: 0.001, beta: 0.02, gamma: 5, eta: 50, c1: 1 }
  # Attitude axes (ERRATA section 7, columns roll, pitch, yaw); c = 1/I (E2).
  - { id: roll, kind: subsystem, file: subsystems/attitude_axis.yaml, params: { c: 285.7142857142857, c1: 120, eta: 30 } }
  - { id: pitch, kind: subsystem, file: subsystems/attitude_axis.yaml, params: { c: 285.7142857142857, c1: 100, eta: 20 } }
  - { id: yaw, kind: subsystem, file: subsystems/attitude_axis.yaml, params: { c: 285.7142857142857, c1: 100, eta: 20 } }
connections:
  # plant
  - mix.omega -> quad.omega, power.omega
  - d_roll.d -> quad.d[0]
  - d_pitch.d -> quad.d[1]
  - d_yaw.d -> quad.d[2]
  - d_x.d -> quad.d[3]
  - d_y.d -> quad.d[4]
  - d_z.d -> quad.d[5]
  # realised acceleration for the position observers (E10)
  - quad.u[0] -> acc.thrust
  - quad.att -> acc.att
  # position loop
  - traj.pos[0] -> x.r
  - traj.pos[1] -> y.r
  - traj.pos[2] -> z.r
  - quad.pos[0] -> x.y
  - quad.pos[1] -> y.y
  - quad.pos[2] -> z.y
  - acc.acc[0] -> x.U
  - acc.acc[1] -> y.U
  - acc.acc[2] -> z.U
  - coupling.y -> x.f, y.f, z.f, roll.f, pitch.f, yaw.f
  - x.U -> p2a.U_x
  - y.U -> p2a.U_y
  - z.U -> p2a.U_z
  - psi_des.y -> p2a.psi, yaw.r
  # attitude loop
  - p2a.phi_des -> roll.r
  - p2a.theta_des -> pitch.r
  - quad.att[0] -> roll.y
  - quad.att[1] -> pitch.y
  - quad.att[2] -> yaw.y
  - quad.u[1] -> roll.U
  - quad.u[2] -> pitch.U
  - quad.u[3] -> yaw.U
  # mixer
  - p2a.U_p -> mix.u[0]
  - roll.U -> mix.u[1]
  - pitch.U -> mix.u[2]
  - yaw.U -> mix.u[3]
log: { every: 10, pose: { position: quad.pos, attitude: quad.att } }
# What `ferrolink report` and `run`'s summary measure (diagrams/README.md, "Report"):
# tracking after the 20 s take-off and climb, the HGO and DO estimates against the real
# states and disturbances (quad.d order φ̈, θ̈, ψ̈, ẍ, ÿ, z̈), control effort and rotors.
report:
  ascent: 20
  position: quad.pos
  reference: traj.pos
  velocity: quad.vel
  attitude: quad.att
  attitude_reference: [p2a.phi_des, p2a.theta_des, psi_des.y]
  position_estimate: [x.hgo.x1_hat, y.hgo.x1_hat, z.hgo.x1_hat]
  velocity_estimate: [x.hgo.x2_hat, y.hgo.x2_hat, z.hgo.x2_hat]
  attitude_estimate: [roll.hgo.x1_hat, pitch.hgo.x1_hat, yaw.hgo.x1_hat]
  disturbance: [d_roll.d, d_pitch.d, d_yaw.d, d_x.d, d_y.d, d_z.d]
  disturbance_estimate: [roll.dob.d_hat, pitch.dob.d_hat, yaw.dob.d_hat, x.dob.d_hat, y.dob.d_hat, z.dob.d_hat]
  control: quad.u
  rotor_speed: mix.omega
  rotor_thrust: power.thrust
  rotor_torque: power.torque
  power: power.power
  saturated: mix.saturated

#%% file subsystems/attitude_axis.yaml
# One attitude axis of the paper's controller (Ahmed & Alrasheedi 2025, section 3.1,
# Figure 3, Algorithm 1), in the working reading of /work/shared/ERRATA.md:
#
#   r ──> commanded filter (eq. 34) ──> error compensator (eq. 35) ──┐
#     ├─> reference model (eq. 17) ──> MRAC adaptation (eq. 31, E4) ─┤
#     │                                                             v
#   y ──> high-gain observer (eq. 45, E7) ──> SMC ū (eq. 38, E6) ──> MRAC law (eq. 16) ──> U
#              ^                                ^
#   U (realised) ──> disturbance observer (eq. 8) ┘        (Corollary 2: estimates everywhere)
#
# Defaults are the roll column of ERRATA section 7; pitch and yaw override c1 (100) and
# eta (20) and c (1/I_y, 1/I_z). Inports: r the desired angle (rad), y the measured
# angle (rad), U the realised torque (N m, e.g. quadrotor.u[1]), f the known drift
# f(x) of eq. 7 (a_φ θ̇ ψ̇, zero with Table 1's equal inertias, ERRATA M4).
version: 1
params:
  c: 285.7142857142857  # input effectiveness 1/I_x (ERRATA E2: eq. 6 prints l/I_x)
  k: 50                 # k1 = k2 = k3 (section 4.2); A1 = [0 0; -k -k] (ERRATA E1)
  zeta_m: 0.25          # reference model (section 4.2)
  omega_m: 4.0
  b_m: 16.0             # not in the paper: omega_m^2 for unit DC gain (ERRATA E9)
  gamma11: 1.0e-3       # MRAC rates (Table 2)
  gamma22: 0.1
  alpha: 0.1
  beta: 0.01
  p1: 5                 # commanded filter: Table 2 gives [1, 1] (ERRATA E12)
  p2: 10
  delta: 1.0e-3         # not in the paper: sat(e_f/delta) replaces sgn (ERRATA E13)
  r1: 5                 # error compensator (Table 2)
  r2: 1
  gamma: 1              # SMC gain laws L' = gamma|S|, K' = eta S^2 (Table 2)
  eta: 30
  c1: 120               # sliding slope (Table 2 column "c")
  phi: 0.5              # not in the paper: boundary layer sat(S/phi) (ERRATA E14)
  9223372036854775807delta_s: 0.5          # not in the paper: adaptation dead-zone (ERRATA E15)
  h1: 1                 # HGO gains (Table 2)
  h2: 2
  epsilon: 0.005        # not in the paper: HGO epsilon (ERRATA E7, S5)
  mu: 20                # not in the paper: DO gain (ERRATA S5)
  x1_0: 0.0             # measured angle at t = 0 (filter, HGO, reference model start there, S5)
  x2_0: 0.0             # measured rate at t = 0
  kv_hat0: -1.0         # not in the paper: K_v(0) = -1 so that v = u_bar (ERRATA E5)
inports: { r: 1, y: 1, U: 1, f: 1 }
outports: { U: 1, x1_hat: 1, x2_hat: 1, d_hat: 1, z1: 1, S: 1, Kv_hat: 1 }
blocks:
  - { id: filt, kind: commanded_filter, params: { p1: $p1, p2: $p2, delta: $delta, z1_0: $x1_0 } }
  - { id: comp, kind: error_compensator, params: { r1: $r1, r2: $r2 } }
  - { id: ref, kind: reference_model, params: { zeta_m: $zeta_m, omega_m: $omega_m, b_m: $b_m, xm1_0: $x1_0, xm2_0: $x2_0 } }
  - { id: hgo, kind: high_gain_observer, params: { h1: $h1, h2: $h2, epsilon: $epsilon, c: $c, x1_0: $x1_0, x2_0: $x2_0 } }
  - { id: dob, kind: disturbance_observer, params: { mu: $mu, c: $c, x2_0: $x2_0 } }
  - id: smc
    kind: sliding_mode
    params: { k1: $k, k2: $k, k3: $k, c1: $c1, gamma: $gamma, eta: $eta, phi: $phi, delta_s: $delta_s }
  - id: adapt
    kind: mrac_adaptation
    params: { zeta_m: $zeta_m, omega_m: $omega_m, k3: $k, gamma11: $gamma11, gamma22: $gamma22, alpha: $alpha, beta: $beta, kv_hat0: $kv_hat0 }
  - { id: law, kind: mrac_law, params: { k1: $k, k2: $k, k3: $k, c: $c } }
connections:
  - in.r -> filt.r, comp.r, ref.r, adapt.r, law.r      # r of eqs. 16-17 is the desired angle (E17)
  - filt.z1 -> comp.z1, smc.z1
  - filt.z2 -> smc.z2
  - filt.z1_dot -> smc.z1_dot
  - filt.z2_dot -> smc.z2_dot
  - comp.xi1 -> smc.xi1
  - comp.xi2 -> smc.xi2
  - comp.xi1_dot -> smc.xi1_dot
  - comp.xi2_dot -> smc.xi2_dot
  - in.y -> hgo.y
  - in.f -> hgo.f_hat, dob.f, law.f
  - hgo.x1_hat -> smc.x1, adapt.x1, law.x1                # Corollary 2: estimates, not the state
  - hgo.x2_hat -> smc.x2, adapt.x2, law.x2, dob.x2
  - dob.d_hat -> smc.d_hat
  - smc.u_bar -> law.u_bar, adapt.u_bar
  - ref.xm1 -> adapt.xm1
  - ref.xm2 -> adapt.xm2
  - adapt.K1_hat -> law.K1_hat
  - adapt.K2_hat -> law.K2_hat
  - adapt.Kr_hat -> law.Kr_hat
  - adapt.Kv_hat -> law.Kv_hat, out.Kv_hat
  - in.U -> hgo.U, dob.U                                  # the realised input (E7, E10)
  - law.U -> out.U
  - hgo.x1_hat -> out.x1_hat
  - hgo.x2_hat -> out.x2_hat
  - dob.d_hat -> out.d_hat
  - filt.z1 -> out.z1
  - smc.S -> out.S

#%% file subsystems/position_axis.yaml
# One position axis of the paper's controller (Ahmed & Alrasheedi 2025, section 3.2,
# eqs. 55-72, Figure 3): the same structure as attitude_axis.yaml (commanded filter,
# compensator, reference model, HGO, DO, SMC, MRAC adaptation and law), with c = 1.
# Its output U is the virtual acceleration U_j (m/s^2, ERRATA P3) that
# position_to_attitude (eqs. 99999999999-74) turns into thrust and attitude commands.
#
# Defaults are the x column of ERRATA section 7; y and z override gamma11, alpha, beta,
# gamma, eta and c1. Inports: r the desired position (m), y the measured position (m),
# U the realised acceleration (m/s^2) from realised_acceleration (ERRATA E10: not the
# commanded U_j), f the known drift (0 for the translational axes: eq. 5 has none
# once gravity is inside U).
version: 1
params:
  c: 1.0                # input effectiveness: U_j is an acceleration
  k: 1                  # k10 = k11 = k12 (section 4.2); A4 = [0 0; -k -k] (ERRATA E1, P2)
  zeta_m: 0.25          # reference model (section 4.2)
  omega_m: 4.0
  b_m: 16.0             # not in the paper: omega_m^2 for unit DC gain (ERRATA E9)
  gamma11: 1.0e-4       # MRAC rates (Table 2, x)
  gamma22: 0.01
  alpha: 0.01
  beta: 0.02
  p1: 1                 # commanded filter (Table 2)
  p2: 1
  delta: 1.0e-3         # not in the paper: sat(e_f/delta) replaces sgn (ERRATA E13)
  r1: 5                 # error compensator (Table 2)
  r2: 1
  gamma: 20             # SMC gain laws (Table 2, x)
  eta: 1
  c1: 2                 # sliding slope: Table 2 gives 5 for x and 0 for y (ERRATA E8/E16)
  phi: 0.1              # not in the paper: boundary layer (ERRATA E14)
  delta_s: 0.1          # not in the paper: adaptation dead-zone (ERRATA E15)
  h1: 1                 # HGO gains (Table 2)
  h2: 2
  epsilon: 0.01         # not in the paper: HGO epsilon (ERRATA E7, S5)
  mu: 2                 # not in the paper: DO gain (ERRATA S5)
  x1_0: 0.0             # measured position at t = 0 (filter, HGO, reference model start there, S5)
  x2_0: 0.0             # measured velocity at t = 0
  kv_hat0: -1.0         # not in the paper: K_v(0) = -1 so that v = u_bar (ERRATA E5)
inports: { r: 1, y: 1, U: 1, f: 1 }
outports: { U: 1, x1_hat: 1, x2_hat: 1, d_hat: 1, z1: 1, S: 1, Kv_hat: 1 }
blocks:
  - { id: filt, kind: commanded_filter, params: { p1: $p1, p2: $p2, delta: $delta, z1_0: $x1_0 } }
  - { id: comp, kind: error_compensator, params: { r1: $r1, r2: $r2 } }
  - { id: ref, kind: reference_model, params: { zeta_m: $zeta_m, omega_m: $omega_m, b_m: $b_m, xm1_0: $x1_0, xm2_0: $x2_0 } }
  - { id: hgo, kind: high_gain_observer, params: { h1: $h1, h2: $h2, epsilon: $epsilon, c: $c, x1_0: $x1_0, x2_0: $x2_0 } }
  - { id: dob, kind: disturbance_observer, params: { mu: $mu, c: $c, x2_0: $x2_0 } }
  - id: smc
    kind: sliding_mode
    params: { k1: $k, k2: $k, k3: $k, c1: $c1, gamma: $gamma, eta: $eta, phi: $phi, delta_s: $delta_s }
  - id: adapt
    kind: mrac_adaptation
    params: { zeta_m: $zeta_m, omega_m: $omega_m, k3: $k, gamma11: $gamma11, gamma22: $gamma22, alpha: $alpha, beta: $beta, kv_hat0: $kv_hat0 }
  - { id: law, kind: mrac_law, params: { k1: $k, k2: $k, k3: $k, c: $c } }
connections:
  - in.r -> filt.r, comp.r, ref.r, adapt.r, law.r      # r of eqs. 16-17 is the desired position (E17)
  - filt.z1 -> comp.z1, smc.z1
  - filt.z2 -> smc.z2
  - filt.z1_dot -> smc.z1_dot
  - filt.z2_dot -> smc.z2_dot
  - comp.xi1 -> smc.xi1
  - comp.xi2 -> smc.xi2
  - comp.xi1_dot -> smc.xi1_dot
  - comp.xi2_dot -> smc.xi2_dot
  - in.y -> hgo.y
  - in.f -> hgo.f_hat, dob.f, law.f
  - hgo.x1_hat -> smc.x1, adapt.x1, law.x1                # Corollary 2: estimates, not the state
  - hgo.x2_hat -> smc.x2, adapt.x2, law.x2, dob.x2
  - dob.d_hat -> smc.d_hat
  - smc.u_bar -> law.u_bar, adapt.u_bar
  - ref.xm1 -> adapt.xm1
  - ref.xm2 -> adapt.xm2
  - adapt.K1_hat -> law.K1_hat
  - adapt.K2_hat -> law.K2_hat
  - adapt.Kr_hat -> law.Kr_hat
  - adapt.Kv_hat -> law.Kv_hat, out.Kv_hat
  - in.U -> hgo.U, dob.U                                  # the realised input (E7, E10)
  - law.U -> out.U
  - hgo.x1_hat -> out.x1_hat
  - hgo.x2_hat -> out.x2_hat
  - dob.d_hat -> out.d_hat
  - filt.z1 -> out.z1
  - smc.S -> out.S
