#!/usr/bin/env bash
# Copy the trained models of the results sweeps (runs/sweeps/...) into results/models/, renamed
# <env>_<agent>[_<variant>]_s<seed>: what evaluate.py needs (config.json, best_model.zip) plus the
# training record (evaluations.json, summary.json). Run from the repository root after the sweeps.
set -euo pipefail
copy() {  # copy <sweep dir> <suffix>
  for trial in "$1"/*/; do
    name=$(basename "$trial"); name=${name%_learning_rate*}
    name=${name/_smoothing0.9/_smooth}; name=${name/_smoothing0_/_}
    [ -f "$trial/best_model.zip" ] || continue
    seed=${name##*_s}; base=${name%_s*}
    dest="results/models/${base}${2}_s${seed}"
    mkdir -p "$dest"
    cp "$trial"/{config.json,best_model.zip,evaluations.json,summary.json} "$dest"/
    if [ -f "$trial/best_vecnormalize.pkl" ]; then cp "$trial/best_vecnormalize.pkl" "$dest"/; fi  # --normalize runs
  done
}
copy runs/sweeps/results ""
copy runs/sweeps/results_long "_150k"
copy runs/sweeps/results_random_smooth "_smooth_150k"
copy runs/sweeps/results_long_lr3e-5 "_lr3e-5_150k"
copy runs/sweeps/results_pd_base "_on_pd"
copy runs/scratch_ppo ""  # bash results/scratch_ppo.sh <env> 0 1 2
