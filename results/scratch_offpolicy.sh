#!/usr/bin/env bash
# SAC or TD3 from scratch with the parts of the PPO recipe (results/scratch_ppo.sh) that apply:
# 1 s decisions (action repeat 10), a zero-initialised action head (the untrained agent is zero
# control), reward normalisation while training, quiet exploration (SAC: gSDE, log std -3,
# resampled every 4 decisions; TD3: Gaussian noise of std 0.05). 8 envs; STEPS decisions per run
# (default 30000 = 300k env steps). Resumable.
# NORM_REWARD=0 trains on the raw reward (the run directory's name then says so).
# Usage: [STEPS=n] [NORM_REWARD=0] bash results/scratch_offpolicy.sh <sac|td3> <env id> <seed> [<seed> ...]
set -euo pipefail
algo="$1"; env="$2"; shift 2
extra=(--normalize-reward); variant=""
if [ "${NORM_REWARD:-1}" = 0 ]; then extra=(--no-normalize-reward); variant="_rawreward"; fi
case "$env" in *Random*) extra+=(--normalize) ;; esac
case "$algo" in
  sac) hp=(use_sde=true sde_sample_freq=4 log_std_init=-3 learning_starts=1000) ;;
  td3) hp=(action_noise_std=0.05 learning_starts=1000) ;;
  *) echo "algo must be sac or td3" >&2; exit 2 ;;
esac
for seed in "$@"; do
  out="runs/scratch_offpolicy/${env}_${algo}_scratch${variant}_s${seed}"
  if [ -f "$out/config.json" ]; then
    python train.py --resume "$out" --no-progress
  else
    python train.py --algo "$algo" --no-residual --env "$env" --n-envs 8 --timesteps "${STEPS:-30000}" \
      --eval-freq 3000 --eval-episodes 4 --checkpoint-freq 5000 --seed "$seed" \
      "${extra[@]}" --action-repeat 10 --zero-init --hp "${hp[@]}" --out "$out" --no-progress
  fi
done
