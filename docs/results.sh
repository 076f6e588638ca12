#!/usr/bin/env bash
# Regenerates every number and figure of docs/results.md: 180 s flights of the paper
# controller and the PID baseline on both trajectories, nominal and with the plant
# perturbed (+30 % mass, +50 % inertia, unknown to the controller), the paper loop
# with its MRAC adaptation off, and one `ferrolink report` per comparison.
#
#   bash docs/results.sh [OUT]      (default OUT = target/results; about 2 min in release)
#
# The figures embedded in docs/results.md are copied from OUT/report-*/ into
# docs/figures/results/ by `bash docs/results.sh --update-figures`.
set -euo pipefail
cd "$(dirname "$0")/.."
update=false
if [[ "${1:-}" == "--update-figures" ]]; then update=true; shift; fi
out="${1:-target/results}"
mkdir -p "$out"
cargo build --release -q -p ferrolink-tools
bin="${CARGO_TARGET_DIR:-target}/release/ferrolink"

# The plant perturbation, applied to the plant block only: every controller and
# observer keeps Table 1's m = 2 kg and I = 0.0035 kg m^2 (same as paper_perturbed.yaml).
perturbed=(--set quad.mass=2.6 --set quad.ix=0.00525 --set quad.iy=0.00525 --set quad.iz=0.00525)
# MRAC adaptation off on all six axes (ERRATA section 5).
mrac_off=()
for axis in x y z roll pitch yaw; do
  for p in gamma11 gamma22 alpha beta; do mrac_off+=(--set "$axis.$p=0"); done
done

fly() { # name diagram [overrides...]
  local name=$1 diagram=$2; shift 2
  echo "== $name: ferrolink run $diagram $* --out $out/$name.mcap"
  "$bin" run -q "$diagram" "$@" --out "$out/$name.mcap"
}

for traj in lissajous helix; do
  fly "paper_$traj" "diagrams/paper_$traj.yaml"
  fly "baseline_$traj" "diagrams/baseline_$traj.yaml"
  fly "paper_${traj}_perturbed" "diagrams/paper_$traj.yaml" "${perturbed[@]}"
  fly "baseline_${traj}_perturbed" "diagrams/baseline_$traj.yaml" "${perturbed[@]}"
  fly "paper_${traj}_mrac_off" "diagrams/paper_$traj.yaml" "${mrac_off[@]}"
  for case in "" _perturbed; do
    "$bin" report "$out/paper_$traj$case.mcap" --vs "$out/baseline_$traj$case.mcap" \
      --out "$out/report-$traj$case"
  done
  "$bin" report "$out/paper_$traj.mcap" --vs "$out/paper_${traj}_mrac_off.mcap" \
    --out "$out/report-${traj}_mrac"
done

if $update; then
  for r in lissajous helix; do
    mkdir -p "docs/figures/results/$r"
    cp "$out/report-$r/"*.png "docs/figures/results/$r/"
  done
fi
echo "reports in $out/report-*/ (index.html, report.md, report.json)"
