#!/usr/bin/env bash
# The README quick start: installs the Debian packages, builds, and runs the main job on an
# embedded default (no download): a short synthetic sequence of the `push-clear` preset (two box
# stacks and a person covering most of the view) with its drifting odometry prior, run through
# `tessera run` as ours-prior (the paper's ours*), prior-only (the prior itself, MP) and
# opencv-rgbd (a static-world peer), and their ATE / RPE / static-dynamic IoU printed side by
# side. When ../shared/data is present, the reference trajectory pair (TUM fr2/desk vs
# ORB-SLAM2) is scored too. The runs take about a minute on two idle cores (the build is extra).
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
summaries=()
for v in ours-prior prior-only opencv-rgbd; do
  echo "== tessera run --variant $v"
  line="$("$bin" run "$seq" --out "$out/run-$v" --variant "$v" | tail -n 1)"
  echo "$line"
  summaries+=("$line")
done
# The summary line reads "... ATE <m> m, RPE <m/s> m/s <deg/s> deg/s, IoU <x> (moving <y>) -> DIR".
# IoU: every stack instance counts dynamic; moving: a stack only while it moves (docs/labels.md).
field() { sed -n "s/.*$1 \([0-9.na-]*\).*/\1/p" <<<"$2"; }
echo
printf '%-12s %10s %12s %12s %8s %8s\n' variant "ATE [m]" "RPE [m/s]" "RPE [deg/s]" IoU moving
for i in "${!summaries[@]}"; do
  l="${summaries[$i]}"
  printf '%-12s %10s %12s %12s %8s %8s\n' "$(cut -d' ' -f1 <<<"$l")" "$(field ATE "$l")" \
    "$(field RPE "$l")" "$(sed -n 's/.* m\/s \([0-9.]*\) deg\/s.*/\1/p' <<<"$l")" \
    "$(field IoU "$l")" "$(sed -n 's/.*(moving \([0-9.na-]*\)).*/\1/p' <<<"$l")"
done
echo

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
