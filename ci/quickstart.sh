#!/usr/bin/env bash
# The README quick start: installs the Debian packages, builds, and runs the main job on an
# embedded default (no download): a short synthetic sequence of the `push-clear` preset (two box
# stacks and a person covering most of the view) with its drifting odometry prior, scored by
# `tessera eval` against its ground truth. Until `tessera run` exists (the SLAM pipeline issue)
# the scored trajectory is the prior itself (the paper's "MP" column). When ../shared/data is
# present, the reference trajectory pair (TUM fr2/desk vs ORB-SLAM2) is scored too.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/ci/install-deps.sh"
bash "$root/ci/build.sh" "$root/build"
bin="$root/build/bin/tessera"
out="$root/out/quickstart"
mkdir -p "$out"

seq="$out/push-clear"
echo "== tessera synth --preset push-clear --frames 150 (5 s at 30 Hz, 640x480)"
"$bin" synth --preset push-clear --frames 150 --out "$seq"
echo "== prior (7 cm/s drift) against ground truth: ATE, RPE over 1 s"
"$bin" eval ate "$seq/groundtruth.txt" "$seq/prior/drift-0.07.txt" --json "$out/prior-ate.json"
"$bin" eval rpe "$seq/groundtruth.txt" "$seq/prior/drift-0.07.txt" --json "$out/prior-rpe.json"

data="${TESSERA_DATA:-$root/../shared/data}"
gt="$data/trajectories/fr2_desk_groundtruth.txt"
est="$data/trajectories/fr2_desk_ORB.txt"
if [ -f "$gt" ] && [ -f "$est" ]; then
  echo "== reference pair: TUM fr2/desk ground truth vs an ORB-SLAM2 estimate (TUM rules)"
  "$bin" eval ate "$gt" "$est" --json "$out/fr2-ate.json"
  "$bin" eval rpe "$gt" "$est" --json "$out/fr2-rpe.json"
  echo "== the same with evo's conventions"
  "$bin" eval ate "$gt" "$est" --mode evo --json "$out/fr2-ate-evo.json"
else
  echo "quickstart: $gt not found (set TESSERA_DATA); skipped the reference pair"
fi
echo "quickstart: results in $out"
