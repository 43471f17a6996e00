#!/usr/bin/env bash
# SAC or TD3 from scratch with the recipes of agents/hyperparams/<algo>.yml (train.py --recipe).
# SAC's: 1 s decisions (action repeat 10), reward normalisation while training, quiet gSDE
# exploration, no uniform-random warm-up, the entropy coefficient starting at 0.01, the previous
# action observed, the force bounded to 15 % of the limits (results/studies/offpolicy_scratch.md,
# "The force bound"). TD3's: its own settings with SAC's force bound.
# 8 envs; STEPS decisions per run (default: the recipe's 100000 = 1M env steps; 4-6 min per run on
# this machine), a validation score every 5000 decisions. Resumable: a run directory that exists
# is continued to its own budget. (The runs before the bound, models/*_sac_scratch_unbounded_s*,
# had 30000 decisions and a validation score every 3000.)
# Usage: [STEPS=n] bash results/scratch_offpolicy.sh <sac|td3> <env id> <seed> [<seed> ...]
set -euo pipefail
algo="$1"; env="$2"; shift 2
case "$algo" in sac|td3) ;; *) echo "algo must be sac or td3" >&2; exit 2 ;; esac
budget=()
[ -z "${STEPS:-}" ] || budget=(--timesteps "$STEPS")
for seed in "$@"; do
  out="runs/scratch_offpolicy/${env}_${algo}_scratch_s${seed}"
  if [ -f "$out/config.json" ]; then
    python train.py --resume "$out" --no-progress
  else
    python train.py --algo "$algo" --no-residual --env "$env" --recipe "${budget[@]}" \
      --eval-freq 5000 --eval-episodes 4 --checkpoint-freq 10000 --seed "$seed" --out "$out" --no-progress
  fi
done
