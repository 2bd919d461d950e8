#!/usr/bin/env bash
# The rendered-image study of docs/accuracy.md: for each seed, simulate a scenario with rendered
# images, run the real detector over them, compare the EKF and the smoother against the truth,
# and take the Cramér–Rao bound of the same detections twice: at the dataset's corner noise
# and at the noise the detector's corners actually carry (their RMS at the truth).
# Usage: rendered_study.sh path/to/camnet SCENARIO FIRST_SEED LAST_SEED OUT
# Then: /usr/bin/python3 apps/scripts/rendered_summary.py OUT
set -euo pipefail
CAMNET=${1:?camnet binary}
SCENARIO=${2:?scenario yaml}
FIRST=${3:?first seed}
LAST=${4:?last seed}
OUT=${5:?output folder}
mkdir -p "$OUT"
for seed in $(seq "$FIRST" "$LAST"); do
  d="$OUT/data$seed"
  "$CAMNET" simulate --scenario "$SCENARIO" --out "$d" --seed "$seed" --render --overwrite -q
  "$CAMNET" detect --dataset "$d" --config config/detector.yaml > "$OUT/detect$seed.txt"
  "$CAMNET" compare --dataset "$d" --out "$OUT/compare$seed" --quiet > "$OUT/compare$seed.txt"
  "$CAMNET" crlb --dataset "$d" --out "$OUT/crlb$seed" > "$OUT/crlb$seed.txt"
  measured=$(/usr/bin/python3 -c "import json; print(json.load(open('$OUT/crlb$seed/crlb.json'))['corner_residual_rms_at_truth_px'])")
  "$CAMNET" crlb --dataset "$d" --out "$OUT/crlb_measured$seed" --pixel-sigma "$measured" \
    > "$OUT/crlb_measured$seed.txt"
  rm -rf "$d"/cam*/data  # the images: 40 MB a seed, not needed any more
  echo "seed $seed done"
done
