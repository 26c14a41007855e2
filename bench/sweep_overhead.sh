#!/usr/bin/env bash
# The sweep machinery's cost: a grid of short cells run by `goalbench sweep run --jobs 1` against
# the same cells run one after the other by `goalbench train` with the same options (what a hand-typed
# loop does). Prints both wall-clock times and the overhead; quote medians of several calls.
#   bench/sweep_overhead.sh [BUILD_DIR] [CELLS] [STEPS]
set -euo pipefail
build=$(realpath "${1:-build}")
cells=${2:-6}
steps=${3:-1000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
seeds=$(seq -s, 1 "$cells")
cat >"$work/grid.yaml" <<YAML
name: overhead
defaults: {task: FetchReach-v1, steps: $steps, eval_every: 500, eval_episodes: 4, hidden: [64, 64], batch_size: 64}
grid:
  seed: [$seeds]
YAML
t0=$(date +%s.%N)
"$build/goalbench" sweep run "$work/grid.yaml" --out "$work/sweep" --jobs 1 >/dev/null 2>&1
t1=$(date +%s.%N)
for s in $(seq 1 "$cells"); do
  "$build/goalbench" train --quiet --task FetchReach-v1 --steps "$steps" --eval-every 500 --eval-episodes 4 \
    --hidden 64 64 --batch-size 64 --seed "$s" --out "$work/train-$s" >/dev/null
done
t2=$(date +%s.%N)
python3 - "$t0" "$t1" "$t2" "$cells" "$steps" <<'PY'
import sys
t0, t1, t2, n = map(float, sys.argv[1:5])
sweep, train = t1 - t0, t2 - t1
print(f"{int(n)} cells of {sys.argv[5]} steps: sweep run {sweep:.2f} s, goalbench train one after the other {train:.2f} s, "
      f"overhead {100 * (sweep / train - 1):+.1f}%")
PY
