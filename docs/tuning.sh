#!/usr/bin/env bash
# Regenerates every number of docs/tuning.md: three tunings with the same budget on the
# same training seeds (the PID baseline, the paper loop as shipped, the paper loop with
# its MRAC adaptation off), then every controller before and after tuning on seeds never
# used in tuning, on the helix, on the perturbed plant (+30 % mass, +50 % inertia) and on
# the 1.4 kg plant, and the tables (docs/tuning/table.py).
#
#   bash docs/tuning.sh [OUT]               (default OUT = target/tuning)
#   bash docs/tuning.sh --update-docs [OUT] (also copies the tunings' summary.md,
#                                            best.yaml and convergence.png and the tables
#                                            into docs/tuning/)
#
# BUDGET (evaluations per tuning, default 199), SEEDS (training seeds, default 3) and
# VSEEDS (validation seeds per case, default 5) are environment variables; the numbers
# in docs/tuning.md are for the defaults. JOBS (default: one per core) never changes a
# number. A tuning interrupted with Ctrl-C is continued by running the script again.
set -euo pipefail
cd "$(dirname "$0")/.."
update=false
if [[ "${1:-}" == "--update-docs" ]]; then update=true; shift; fi
out="${1:-target/tuning}"
budget="${BUDGET:-199}"
seeds="${SEEDS:-3}"
vseeds="${VSEEDS:-5}"
jobs=()
if [[ -n "${JOBS:-}" ]]; then jobs=(--jobs "$JOBS"); fi
mkdir -p "$out"
cargo build --release -q -p ferrolink-tools
bin="${CARGO_TARGET_DIR:-target}/release/ferrolink"

# What is minimised: the position RMSE after the 20 s ascent summed over the axes (m),
# plus 1 cm per second with a rotor clamped, so a tuning cannot buy tracking with
# saturated rotors. The mean over the training seeds; a diverged run scores 1e6.
objective='pos_rmse_x + pos_rmse_y + pos_rmse_z + 0.01*saturation_time'

# MRAC adaptation off on all six axes (ERRATA section 5), as in docs/results.sh.
mrac_off=()
for axis in x y z roll pitch yaw; do
  for p in gamma11 gamma22 alpha beta; do mrac_off+=(--set "$axis.$p=0"); done
done

# The paper loop's tuned gains: per position axis the sliding slope c1, the adaptive
# surface-gain rate eta and the disturbance-observer gain mu; the roll and pitch
# sliding slopes. Ranges of two decades around the shipped values, searched in log.
paper_params=()
for axis in x y z; do
  paper_params+=(--param "$axis.c1=0.1:20:log" --param "$axis.eta=0.1:300:log" --param "$axis.mu=0.2:20:log")
done
paper_params+=(--param "roll.c1=10:1000:log" --param "pitch.c1=10:1000:log")
# The PID's six gains (diagram parameters), two decades around the hand tuning.
pid_params=(
  --param kp_pos=0.4:40:log --param ki_pos=0.05:10:log --param kd_pos=0.3:30:log
  --param kp_att=0.1:20:log --param ki_att=0.1:30:log --param kd_att=0.01:1:log
)

tune() { # name diagram [args...]
  local name=$1 diagram=$2; shift 2
  local dir="$out/tune-$name"
  local resume=()
  if [[ -f "$dir/history.csv" ]]; then resume=(--resume "$dir"); fi
  echo "== tune $name: ferrolink tune $diagram ... --budget $budget --seeds $seeds"
  "$bin" tune "$diagram" "$@" --objective "$objective" --seeds "$seeds" --budget "$budget" \
    "${jobs[@]}" --out "$dir" "${resume[@]}" | tee "$out/tune-$name.log"
}
tune pid diagrams/baseline_lissajous.yaml "${pid_params[@]}"
tune paper diagrams/paper_lissajous.yaml "${paper_params[@]}"
tune paper_mrac_off diagrams/paper_lissajous.yaml "${paper_params[@]}" "${mrac_off[@]}"

# Validation: seeds from base 1000 (replicates 1000, SplitMix64(1000, r)), none of them
# a training seed (0, SplitMix64(0, r)).
perturbed=(--set quad.mass=2.6 --set quad.ix=0.00525 --set quad.iy=0.00525 --set quad.iz=0.00525)
validate() { # controller stage diagram-prefix [sets...]
  local ctl=$1 stage=$2 prefix=$3; shift 3
  local tuned=()
  if [[ $stage == after ]]; then tuned=(--set-file "$out/tune-$ctl/best.yaml"); fi
  for case in seeds helix perturbed light; do
    local traj=lissajous plant=()
    case $case in
      helix) traj=helix ;;
      perturbed) plant=("${perturbed[@]}") ;;
      light) plant=(--set quad.mass=1.4) ;;
    esac
    "$bin" sweep "diagrams/${prefix}_$traj.yaml" "${tuned[@]}" "$@" "${plant[@]}" \
      --set sim.seed=1000 --seeds "$vseeds" "${jobs[@]}" -q --out "$out/val/$ctl-$stage-$case"
  done
}
for stage in before after; do
  echo "== validate, $stage tuning"
  validate pid $stage baseline
  validate paper $stage paper
  validate paper_mrac_off $stage paper "${mrac_off[@]}"
done

python3 docs/tuning/table.py "$out" > "$out/tables.md"
if $update; then
  for name in pid paper paper_mrac_off; do
    mkdir -p "docs/tuning/$name"
    cp "$out/tune-$name/"{best.yaml,summary.md,convergence.png} "docs/tuning/$name/"
  done
  cp "$out/tables.md" docs/tuning/tables.md
fi
echo "tables: $out/tables.md"
