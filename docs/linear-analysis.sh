#!/usr/bin/env bash
# Regenerates the study of docs/linear-analysis.md: the PID baseline and the paper loop
# trimmed at hover, their loops opened one at a time, the Bode plots and margins under
# docs/linear-analysis/CASE/ and the tables between the study markers of the doc
# (docs/linear-analysis/table.py).
#
#   bash docs/linear-analysis.sh [OUT]      (default OUT = target/linear-analysis: the
#                                            printed models, logs and --out JSON)
#
# Every number is deterministic (no random block contributes: the disturbances are set
# to zero), so a second run rewrites the same figures and tables.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-target/linear-analysis}"
mkdir -p "$out"
cargo build --release -q -p ferrolink-tools
bin="${CARGO_TARGET_DIR:-target}/release/ferrolink"

# Hover: the Lissajous flattened to its offset (0, 0, 5) m and every disturbance of
# section 4.1.2 off (a uniform range of [0, 1e-300] rad/s^2: the block wants max > min;
# the harmonic exosystem started at rest). The diagrams are the shipped ones.
hover=(--set 'traj.amplitude=[0,0,0]' --set d_roll.variance=0 --set d_pitch.minimum=0
  --set d_pitch.maximum=1e-300 --set d_yaw.noise_power=0 --set 'd_x.xi0=[0,0]'
  --set d_y.kappa=0 --set d_z.v=0 --set d_z.kappa=0)
# The paper loop's adaptive states (MRAC gains, SMC surface gains) form a continuum of
# equilibria whose rates vanish with the tracking error: they are freed (held where the
# flight left them, a frozen-parameter linearisation) and their rates reported.
paper_free=()
for axis in x y z roll pitch yaw; do paper_free+=(--trim-free "$axis.adapt" --trim-free "$axis.smc"); done

case_() { # name diagram at [args...]
  local name=$1 diagram=$2 at=$3; shift 3
  echo "== $name: ferrolink linearize $diagram --at $at --trim $*"
  "$bin" linearize "$diagram" "${hover[@]}" --at "$at" --trim "$@" \
    --out "$out/$name.json" > "$out/$name.log"
  grep -E '^(margins|  gain margin|  phase margin|  closed-loop)' "$out/$name.log" || true
}
base=diagrams/baseline_lissajous.yaml
paper=diagrams/paper_lissajous.yaml
# The PID baseline, from its state at 20 s (climbed to 5 m).
case_ pid_roll "$base" 20 --open 'mix.u[1]' --bode docs/linear-analysis/pid_roll
case_ pid_pitch "$base" 20 --open 'mix.u[2]' --bode docs/linear-analysis/pid_pitch
case_ pid_yaw "$base" 20 --open 'mix.u[3]' --bode docs/linear-analysis/pid_yaw
case_ pid_roll_inner "$base" 20 --set kp_pos=0 --set ki_pos=0 --set kd_pos=0 \
  --open 'mix.u[1]' --bode docs/linear-analysis/pid_roll_inner
case_ pid_x "$base" 20 --open p2a.U_x --bode docs/linear-analysis/pid_x
case_ pid_y "$base" 20 --open p2a.U_y --bode docs/linear-analysis/pid_y
case_ pid_z "$base" 20 --open p2a.U_z --bode docs/linear-analysis/pid_z
case_ pid_closed "$base" 20 --input 'quad.d[phi]' --output 'quad.att[phi]' --output 'mix.omega'
# The paper loop, from its state at 30 s.
case_ paper_roll "$paper" 30 "${paper_free[@]}" --open 'mix.u[1]' --bode docs/linear-analysis/paper_roll
case_ paper_pitch "$paper" 30 "${paper_free[@]}" --open 'mix.u[2]' --bode docs/linear-analysis/paper_pitch
case_ paper_x "$paper" 30 "${paper_free[@]}" --open p2a.U_x --bode docs/linear-analysis/paper_x
case_ paper_closed "$paper" 30 "${paper_free[@]}" --input 'quad.d[phi]' --output 'quad.att[phi]' \
  --output roll.smc.S --output 'mix.omega'

python3 docs/linear-analysis/table.py "$out" docs/linear-analysis.md
echo "tables written into docs/linear-analysis.md; models and logs in $out"
