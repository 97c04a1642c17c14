#!/usr/bin/env bash
# The README quick start: installs the Debian packages, builds, and runs the main job.
# Until `tessera run` exists (the SLAM pipeline issue), the main job is the evaluation of the
# reference trajectory pair in ../shared/data/trajectories (TUM fr2/desk ground truth and an
# ORB-SLAM2 estimate), printed exactly like the TUM benchmark scripts print it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/ci/install-deps.sh"
bash "$root/ci/build.sh" "$root/build"
data="${TESSERA_DATA:-$root/../shared/data}"
gt="$data/trajectories/fr2_desk_groundtruth.txt"
est="$data/trajectories/fr2_desk_ORB.txt"
if [ ! -f "$gt" ] || [ ! -f "$est" ]; then
  echo "quickstart: $gt not found; set TESSERA_DATA to the folder holding trajectories/." >&2
  exit 1
fi
out="$root/out/quickstart"
mkdir -p "$out"
echo "== tessera eval ate (TUM evaluate_ate.py rules)"
"$root/build/bin/tessera" eval ate "$gt" "$est" --json "$out/ate.json" --save-aligned "$out/aligned.txt"
echo "== tessera eval rpe --delta 1 --delta-unit s (TUM evaluate_rpe.py --fixed_delta rules)"
"$root/build/bin/tessera" eval rpe "$gt" "$est" --json "$out/rpe.json"
echo "== tessera eval ate --mode evo (evo_ape -a conventions)"
"$root/build/bin/tessera" eval ate "$gt" "$est" --mode evo --json "$out/ate-evo.json"
echo "quickstart: JSON results and the aligned estimate are in $out"
