#!/usr/bin/env bash
# The paper's method and the improved one side by side, and each fix of EQUATIONS.md section 9
# switched alone: error one second ahead (scored by ../shared/tools/score_predictions.py over
# the second half of each input) and generation from memory (the Fig. 5 experiment: learn,
# then feed predictions back for 120 s with g_p = 0.01). Prints a Markdown table.
# Usage: scripts/compare_variants.sh [BUILD_DIR]   (run scripts/setup.sh first)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build}/bin/sticky-hands
score=../shared/tools/score_predictions.py
data=../shared/data
[ -x "$bin" ] || { echo "compare: $bin not built (run scripts/setup.sh)" >&2; exit 1; }
[ -f "$score" ] || { echo "compare: $score is absent" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# inputs at 10 Hz in the robot frame (the scorer indexes samples, so resample here once)
for s in 1 2 3; do
  "$bin" trajectory --name torsion-loop --seconds 90 --noise 0.002 --seed $s --out "$work/loop$s.csv"
done
have_data=0
if [ -d "$data" ]; then
  have_data=1
  "$bin" learn --input "$data/dfki-hand-embodiment/recording_hand_top.csv" --recenter 0.18 0.28 0.30 \
    --horizon 1 --predictions /dev/null >/dev/null 2>&1 || true
fi
resample() {  # input, output, time scale: writes the learner's own 10 Hz samples
  python3 - "$1" "$2" "$3" <<'PY'
import csv, sys
src, dst, scale = sys.argv[1], sys.argv[2], float(sys.argv[3])
R = [(float(r['t']) * scale, float(r['x']), float(r['y']), float(r['z'])) for r in csv.DictReader(open(src))]
m = [sum(r[i] for r in R) / len(R) for i in (1, 2, 3)]
c = (0.18, 0.28, 0.30)
out, j, k = [], 0, 0
while True:
    t = R[0][0] + k * 0.1
    if t > R[-1][0] + 1e-9: break
    while j + 2 < len(R) and R[j + 1][0] < t: j += 1
    f = min(max((t - R[j][0]) / (R[j + 1][0] - R[j][0]), 0.0), 1.0)
    out.append((t,) + tuple((1 - f) * R[j][i] + f * R[j + 1][i] - m[i - 1] + c[i - 1] for i in (1, 2, 3)))
    k += 1
with open(dst, 'w') as fo:
    fo.write('t,x,y,z\n')
    for r in out: fo.write('%.6f,%.9f,%.9f,%.9f\n' % r)
PY
}
if [ $have_data = 1 ]; then
  resample "$data/dfki-hand-embodiment/recording_hand_top.csv" "$work/reach.csv" 1
  resample "$data/cmu-salsa/60_01_scaled_rHand_rootrel.csv" "$work/salsa.csv" 3
fi

configs=(
  "paper|variant=paper"
  "paper + vector_average|variant=paper vector_average=1"
  "paper + const_extrapolation|variant=paper const_extrapolation=1"
  "paper + tracker|variant=paper tracker=1"
  "paper + bend_scale|variant=paper bend_scale=1"
  "paper + damping (gd, gs)|variant=paper gd=0.1 gs=0.04"
  "paper + sg_smoothing|variant=paper sg_smoothing=1"
  "paper + arbiter|variant=paper arbiter=1"
  "improved|variant=improved"
  "improved - vector_average|vector_average=0"
  "improved - const_extrapolation|const_extrapolation=0"
  "improved - tracker|tracker=0"
  "improved - bend_scale|bend_scale=0"
  "improved - damping|gd=0 gs=0"
  "improved - sg_smoothing|sg_smoothing=0"
  "improved - arbiter|arbiter=0"
  "improved + literal_match|literal_match=1"
)

err() {  # case.csv, set-args -> "learner cv nn" at h = 10, in cm
  "$bin" learn --input "$1" --predictions "$work/p.csv" $2 >/dev/null 2>&1
  python3 "$score" "$1" "$work/p.csv" --json | python3 -c \
    'import json,sys; r=json.load(sys.stdin)["10"]; print("%.2f %.2f %.2f" % (r["learner"]*100, r["cv"]*100, r["nn"]*100))'
}
gen() {  # case.csv, set-args -> "median max speed%"
  "$bin" learn --input "$1" --horizon 1 $2 --set gp=0.01 --generate 120 --generated "$work/g.csv" 2>/dev/null |
    python3 -c 'import json,sys; g=json.load(sys.stdin)["generated"]; print("%.2f %.2f %.0f" % (g["median_distance_m"]*100, g["max_distance_m"]*100, g["speed_ratio"]*100))'
}
fmt() {  # a number that may have run away
  python3 -c 'import sys; v=float(sys.argv[1]); print(("%.2f" % v) if v < 1000 else ">1000")' "$1"
}

echo "| configuration | loop: 1 s error, cm (x const-v) | loop: generation median / max cm, speed | reaching: 1 s error, cm (x const-v) | dance: 1 s error, cm (x const-v) |"
echo "|---|---|---|---|---|"
for entry in "${configs[@]}"; do
  name=${entry%%|*}
  sets=""
  for kv in ${entry#*|}; do sets="$sets --set $kv"; done
  # the loop: three noise seeds, mean of each figure
  le=0; lc=0; gm=0; gx=0; gs=0
  for s in 1 2 3; do
    read -r a b _ <<<"$(err "$work/loop$s.csv" "$sets")"
    read -r m x v <<<"$(gen "$work/loop$s.csv" "$sets")"
    le=$(python3 -c "print($le+$a/3)"); lc=$(python3 -c "print($lc+$b/3)")
    gm=$(python3 -c "print($gm+$m/3)"); gx=$(python3 -c "print(max($gx,$x))"); gs=$(python3 -c "print($gs+$v/3)")
  done
  loop_cell=$(python3 -c "print('%s (%.2f)' % (('%.2f' % $le) if $le < 1000 else '>1000', $le/$lc))")
  gen_cell="$(fmt "$gm") / $(fmt "$gx"), $(python3 -c "v=$gs; print(('%.0f%%' % v) if v < 1000 else '>1000%')")"
  reach_cell="-"; dance_cell="-"
  if [ $have_data = 1 ]; then
    read -r a b _ <<<"$(err "$work/reach.csv" "$sets")"; reach_cell=$(python3 -c "print('%s (%.2f)' % (('%.2f' % $a) if $a < 1000 else '>1000', $a/$b))")
    read -r a b _ <<<"$(err "$work/salsa.csv" "$sets")"; dance_cell=$(python3 -c "print('%s (%.2f)' % (('%.2f' % $a) if $a < 1000 else '>1000', $a/$b))")
  fi
  echo "| $name | $loop_cell | $gen_cell | $reach_cell | $dance_cell |"
done
# the baselines of the scorer, for reference
read -r _ c n <<<"$(err "$work/loop1.csv" "")"
echo
echo "Baselines (loop seed 1): constant velocity $c cm, unbounded nearest-neighbour memory $n cm."
if [ $have_data = 1 ]; then
  read -r _ c n <<<"$(err "$work/reach.csv" "")"; echo "Reaching: constant velocity $c cm, nearest-neighbour $n cm."
  read -r _ c n <<<"$(err "$work/salsa.csv" "")"; echo "Dance: constant velocity $c cm, nearest-neighbour $n cm."
fi
