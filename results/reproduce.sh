#!/usr/bin/env bash
# Rebuild every table and plot of results/ from the committed models (deterministic: the same
# numbers to the last digit). A few minutes on the 2-core machine.
set -euo pipefail
baselines=(zero pd sgn adaptive adaptive_pd)
for env in RiserVessel3D-v0 RiserVessel3DRandom-v0; do
  python evaluate.py --env "$env" --policies "${baselines[@]}" results/models/"$env"_* \
    --episodes 20 --seed 20000 --trace zero pd adaptive results/models/"$env"_ppo_residual_s0 \
    --out results/"$env"
done
python results/aggregate.py results/RiserVessel3D-v0 results/RiserVessel3DRandom-v0
