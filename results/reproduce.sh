#!/usr/bin/env bash
# Rebuild every table and plot of results/ from the committed models (deterministic: the same
# numbers to the last digit), and the README's headline table from results/headline.json.
# A few minutes on the 2-core machine. Models trained on an earlier task version (their
# directory names say which) are scored on the current one.
set -euo pipefail
baselines=(zero pd sgn adaptive adaptive_pd lqg adaptive_kf sgn_kf pd_kf)
version=v1
for task in RiserVessel3D RiserVessel3DRandom; do
  env="$task-$version"
  python evaluate.py --env "$env" --policies "${baselines[@]}" results/models/"$task"-v*_* \
    --episodes 20 --seed 20000 --trace zero pd adaptive lqg results/models/"$task"-v*_ppo_residual_s0 \
    --out results/"$env"
done
python results/aggregate.py results/RiserVessel3D-$version results/RiserVessel3DRandom-$version
# learning curves (validation seeds 10000+): PPO from scratch (the recipe, actions ramped; and
# the held recipe before it, 5 seeds), residual PPO (gamma 0.99: 1M, 3 seeds per task; 2M, 5
# seeds; 2M on the tuned PD, 5 seeds; the nominal recipe's gamma 0.999, 2M, 5 seeds), SAC and TD3
# from scratch (the recipes with the force bound, 3 seeds per task; SAC before the bound: 3 seeds
# nominal, 1 random), recurrent PPO, residual SAC and TD3 (the recipes, on the law and on PD,
# 3 seeds per task)
for task in RiserVessel3D RiserVessel3DRandom; do
  for agent in ppo_scratch ppo_scratch_hold ppo_residual_recipe_1M ppo_residual_recipe_2M ppo_residual_recipe_2M_on_pd \
      ppo_residual_horizon_2M sac_scratch sac_scratch_unbounded td3_scratch ppo_lstm_scratch \
      sac_residual_recipe sac_residual_recipe_on_pd td3_residual_recipe td3_residual_recipe_on_pd; do
    runs=(results/models/"$task"-v1_"$agent"_s*)
    [ -e "${runs[0]}" ] || continue  # not trained on this task
    python results/learning_curves.py results/curves/"$task"-v1_"$agent" "${runs[@]}"
  done
done
# the gradient-trained policies' training curves (python -m agents.apg; 3 seeds per task; the
# residual on PD with 20 s windows, random task, 3 seeds; the residual with rate penalty 50,
# nominal task, 3 seeds)
python results/apg_curve.py results/curves/apg.png results/models/*_apg_s* results/models/*_apg_residual_s* \
  results/models/*_apg_residual_on_pd_w200_s* results/models/*_apg_residual_rate50_s*
