#!/usr/bin/env bash
# Installs, builds and runs the main job: the Fetch task-suite benchmark against MuJoCo on the
# reference models, scripted rollouts of every Fetch task with a step trace, and the backends
# compared (table and divergence plot), into ./out.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
mkdir -p out
./build/goalbench bench physics --task all --steps 2000 | tee out/bench-physics.txt
./build/goalbench bench physics --task all --steps 2000 --json > out/bench-physics.json
for task in $(./build/goalbench list); do
  ./build/goalbench rollout --task "$task" --policy scripted --episodes 20 --seed 0 \
    --json --trace "out/$task-scripted.csv" > "out/$task-scripted.json"
  echo "$task scripted expert: $(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["success_rate"])' "out/$task-scripted.json") success over 20 episodes"
done
./build/goalbench compare --task all --episodes 5 --seed 0 --out out/compare
echo "written: out/bench-physics.{txt,json}, out/<task>-scripted.{json,csv}, out/compare/{compare.md,divergence.png}"
