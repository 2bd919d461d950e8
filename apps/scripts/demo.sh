#!/usr/bin/env bash
# The main job on the embedded default scenario (config/office.yaml), into OUT.
# Usage: demo.sh path/to/camnet OUT
set -euo pipefail
CAMNET=${1:?camnet binary}
OUT=${2:-out/demo}
mkdir -p "$OUT"

echo "== camnet version"
"$CAMNET" version

echo "== the robot's target (config/target_paper.yaml)"
"$CAMNET" target --config config/target_paper.yaml | tee "$OUT/target.txt"
"$CAMNET" target --config config/target_paper.yaml --render-panel 0 --dpi 300 --out "$OUT/panel0.png"

echo "== simulate the office scenario with rendered images (config/office.yaml)"
"$CAMNET" simulate --scenario config/office.yaml --out "$OUT/office" --seed 1 --render --overwrite

echo "== detect the target's tags in every rendered image (config/detector.yaml)"
"$CAMNET" detect --dataset "$OUT/office" --config config/detector.yaml

echo "== done: results in $OUT (the calibration, EKF and smoother stages are not in the demo yet)"
