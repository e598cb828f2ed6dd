#!/usr/bin/env bash
# tests/soak/cat_hour.sh [SECONDS] [SINEW]: a long run that must stay honest. The cat hindlimb
# at dt 1 ms for SECONDS of simulated time (default 3600, one hour), every muscle excited
# cyclically (0.05..0.45, 1 s period, phases spread over the muscles), spindles, tendon organs
# and energetics on. Passes when the run exits 0, no output value is NaN or infinite, every
# afferent stays in [0, 1000] pps, and resident memory is flat after the first second of
# wall time (growth under 1 MiB). Prints the figures. Not part of ctest (minutes long).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
seconds=${1:-3600}
sinew=${2:-$root/build/sinew}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
limb=$root/limbs/cat_hindlimb.xml
mapfile -t muscles < <(grep -o '<muscle name="[^"]*"' "$limb" | sed 's/.*name="//; s/"//')
# the excitation table: a row every 25 ms
awk -v T="$seconds" -v names="${muscles[*]}" 'BEGIN {
  n = split(names, m, " ");
  printf "t"; for (i = 1; i <= n; i++) printf ",%s", m[i]; printf "\n";
  pi = 3.14159265358979;
  for (k = 0; k * 0.025 <= T + 1e-9; k++) {
    t = k * 0.025; printf "%.3f", t;
    for (i = 1; i <= n; i++) printf ",%.6f", 0.25 + 0.2 * sin(2 * pi * t + 2 * pi * (i - 1) / n);
    printf "\n";
  }
}' > "$work/exc.csv"
echo "soak: ${#muscles[@]} muscles, $seconds s simulated at dt 1 ms, outputs every 0.1 s"
start=$(date +%s.%N)
"$sinew" run "$limb" --duration "$seconds" --excitation "$work/exc.csv" --out-dt 0.1 --out "$work/out" 2>"$work/stderr" &
pid=$!
samples=()
t0=$(date +%s.%N)
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/^VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
  [ -n "$rss" ] && samples+=("$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN {printf "%.3f", a - b}') $rss")
  sleep 0.5
done
rc=0
wait "$pid" || rc=$?
wall=$(awk -v a="$(date +%s.%N)" -v b="$start" 'BEGIN {printf "%.3f", a - b}')
cat "$work/stderr" | tr '\r' '\n' | grep -v '^$' | tail -2
if [ "$rc" -ne 0 ]; then echo "soak: FAILED: sinew run exited $rc"; exit 1; fi
# resident memory: the first sample past 1 s of wall time against the largest after it
first=""; peak=0; last=0
for s in "${samples[@]}"; do
  read -r t kb <<<"$s"
  if [ -z "$first" ] && awk -v t="$t" 'BEGIN {exit !(t >= 1)}'; then first=$kb; fi
  if [ -n "$first" ]; then [ "$kb" -gt "$peak" ] && peak=$kb; last=$kb; fi
done
[ -z "$first" ] && { echo "soak: FAILED: the run ended before a memory sample past 1 s"; exit 1; }
growth=$((peak - first))
echo "soak: resident memory ${first} kB at 1 s, peak ${peak} kB, last ${last} kB (growth ${growth} kB, ${#samples[@]} samples)"
# every value finite; every afferent in [0, 1000] pps
python3 - "$work/out" <<'PY'
import csv, math, sys
d = sys.argv[1]
bad = 0
for name in ("kinematics.csv", "muscles.csv", "afferents.csv"):
    with open(f"{d}/{name}") as f:
        r = csv.reader(f)
        head = next(r)
        rows = 0; worst = 0.0
        for row in r:
            rows += 1
            for h, v in zip(head, row):
                x = float(v)
                if not math.isfinite(x):
                    bad += 1; print(f"soak: {name}: {h} = {v} at t = {row[0]}")
                if name == "afferents.csv" and h != "t":
                    worst = max(worst, x)
                    if not (0.0 <= x <= 1000.0):
                        bad += 1; print(f"soak: {name}: {h} = {v} at t = {row[0]}")
        extra = f", afferents at most {worst:.1f} pps" if name == "afferents.csv" else ""
        print(f"soak: {name}: {rows} rows, {len(head)} columns, all finite{extra}" if not bad else f"soak: {name}: {rows} rows")
sys.exit(1 if bad else 0)
PY
echo "soak: wall time ${wall} s ($(awk -v s="$seconds" -v w="$wall" 'BEGIN {printf "%.1f", s / w}') sim-s/wall-s)"
if [ "$growth" -ge 1024 ]; then echo "soak: FAILED: resident memory grew by ${growth} kB"; exit 1; fi
echo "soak: passed"
