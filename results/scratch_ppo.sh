#!/usr/bin/env bash
# PPO from scratch with the recipe that stopped the divergence (agents/hyperparams/ppo.yml, read by
# train.py --recipe; results/studies/ppo_divergence.md): reward
# normalisation while training, tanh-squashed actions,
# 1 s decisions (action repeat 10), zero-initialised action head (the untrained agent is zero
# control), quiet gSDE exploration (log std -3) resampled every 4 decisions. 64 envs;
# STEPS decisions per run (default 200000 = 2M env steps of 0.1 s; 2-3 min alone on the
# 2-core machine). Resumable: a run directory that exists is continued to its own budget.
# On the random task the observations are normalised too (--normalize): its initial slope rates
# reach 40 observation units, and without it the recipe degrades there (119 to 212).
# REPEAT (default 10) and GAMMA (default 0.99) change the decision interval and the discount
# (the run directory's name then says so); STEPS stays in decisions. RAMP=1 / RAMP=0 ramps each
# action in over its interval (--action-ramp) / holds it, whatever the recipe says (the name
# then says ramp / hold). SCALE=s bounds the agent's force to s of the limits (--action-scale;
# name: _scale<s>), HISTORY=h stacks the last h observations (--history; name: _history<h>).
# Usage: [STEPS=n] [REPEAT=k] [GAMMA=g] [RAMP=0|1] [SCALE=s] [HISTORY=h] bash results/scratch_ppo.sh <env id> <seed> ...
set -euo pipefail
env="$1"; shift
repeat="${REPEAT:-10}"; gamma="${GAMMA:-0.99}"
variant=""
[ "$repeat" = 10 ] || variant="${variant}_repeat${repeat}"
[ "$gamma" = 0.99 ] || variant="${variant}_gamma${gamma}"
scale="${SCALE:-1}"; history="${HISTORY:-1}"
[ "$scale" = 1 ] || variant="${variant}_scale${scale}"
[ "$history" = 1 ] || variant="${variant}_history${history}"
ramp=()
case "${RAMP:-}" in
  1) ramp=(--action-ramp); variant="${variant}_ramp" ;;
  0) ramp=(--no-action-ramp); variant="${variant}_hold" ;;
  "") ;;
  *) echo "RAMP must be 0 or 1" >&2; exit 2 ;;
esac
for seed in "$@"; do
  out="runs/scratch_ppo/${env}_ppo_scratch${variant}_s${seed}"
  if [ -f "$out/config.json" ]; then
    python train.py --resume "$out" --no-progress
  else
    python train.py --algo ppo --no-residual --env "$env" --recipe --timesteps "${STEPS:-200000}" \
      --eval-freq 25000 --eval-episodes 4 --checkpoint-freq 50000 --seed "$seed" \
      --action-repeat "$repeat" --hp gamma="$gamma" "${ramp[@]}" --action-scale "$scale" --history "$history" \
      --out "$out" --no-progress
  fi
done
