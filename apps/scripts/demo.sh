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

echo "== calibrate every camera from its images of the target"
"$CAMNET" calibrate --dataset "$OUT/office" --out "$OUT/calibration"

echo "== map: the EKF online and the smoother offline (results/ekf, results/smoother)"
"$CAMNET" map --dataset "$OUT/office" --backend both --out "$OUT/results"
"$CAMNET" eval --dataset "$OUT/office" --results "$OUT/results/ekf"
"$CAMNET" eval --dataset "$OUT/office" --results "$OUT/results/smoother"

echo "== compare the two back-ends on the same data (compare/metrics.json)"
"$CAMNET" compare --dataset "$OUT/office" --out "$OUT/compare"

echo "== figures and report (matplotlib)"
/usr/bin/python3 apps/scripts/demo_report.py "$OUT/office" "$OUT/compare" "$OUT"

echo "== done: $OUT/report.md, $OUT/map.png, $OUT/errors.png, $OUT/compare/metrics.json"
