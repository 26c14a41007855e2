#!/usr/bin/env bash
# Installs, builds and runs the main job, into ./out: SAC+HER trained on FetchReach-v1 (a learning
# curve over two seeds with its confidence band, and a video of the trained policy), the task-suite benchmark against MuJoCo on the
# reference models, the learner benchmark, scripted rollouts of every task with a step trace, and the
# backends compared (table and divergence plot).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
mkdir -p out
rm -rf out/train
for seed in 1 2; do
  ./build/goalbench train --task FetchReach-v1 --her --steps 10000 --seed "$seed" --out "out/train/FetchReach-v1-sac-her-seed$seed"
done
./build/goalbench eval --run out/train/FetchReach-v1-sac-her-seed1 --episodes 100 | tee out/train/eval.txt
./build/goalbench plot out/train/FetchReach-v1-sac-her-seed* --out out/train/FetchReach-v1-learning.png
./build/goalbench render --task FetchReach-v1 --policy out/train/FetchReach-v1-sac-her-seed1 --episodes 4 --seed 1000000000 \
  --out out/train/FetchReach-v1-trained.mp4
./build/goalbench bench learner | tee out/bench-learner.txt
./build/goalbench bench physics --task all --steps 2000 | tee out/bench-physics.txt
./build/goalbench bench physics --task all --steps 2000 --json > out/bench-physics.json
for task in $(./build/goalbench list); do
  ./build/goalbench rollout --task "$task" --policy scripted --episodes 20 --seed 0 \
    --json --trace "out/$task-scripted.csv" > "out/$task-scripted.json"
  echo "$task scripted expert: $(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["success_rate"])' "out/$task-scripted.json") success over 20 episodes"
done
./build/goalbench compare --task all --episodes 5 --seed 0 --out out/compare
echo "written: out/train/ (runs, FetchReach-v1-learning.png, FetchReach-v1-trained.mp4), out/bench-{physics,learner}.txt,"
echo "         out/bench-physics.json,"
echo "         out/<task>-scripted.{json,csv}, out/compare/{compare.md,divergence.png}"
