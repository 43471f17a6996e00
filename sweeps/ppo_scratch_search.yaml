# Ray Tune search for PPO from scratch around the shipped recipe (agents/hyperparams/ppo.yml),
# nominal task:
#   python sweep.py sweeps/ppo_scratch_search.yaml
# Random search (seeded), 10 samples of 50000 decisions (500k env steps, a quarter of the
# recipe's budget), every other setting from the recipe (train.py --recipe). Objective: the mean
# episode cost on 8 *validation* episodes, seeds 15000-15007 (never the held-out 20000+).
#   hp.gamma          the discount at 1 s decisions: 0.98 sees ~50 s ahead, 0.999 ~1000 s (the
#                     heave mode's period is 139 s)
#   hp.gae_lambda     GAE's bias-variance trade
#   hp.learning_rate  Adam's step size
#   hp.log_std_init   the initial exploration noise (log std in action units; the recipe's -3
#                     is 0.5 MN on a 10 MN limit)
# Writes runs/sweeps/ppo_scratch_search/best_config.json.
name: ppo_scratch_search
out: runs/sweeps/ppo_scratch_search
search:
  num_samples: 10
  seed: 0
  metric: score
  space:
    hp.gamma: {choice: [0.98, 0.99, 0.995, 0.999]}
    hp.gae_lambda: {uniform: [0.8, 0.99]}
    hp.learning_rate: {loguniform: [3.0e-5, 3.0e-4]}
    hp.log_std_init: {uniform: [-4.0, -2.0]}
grid:
  algo: [ppo]
train:
  env: RiserVessel3D-v1
  residual: false
  recipe: true
  seed: 0
  timesteps: 50000
  eval_freq: 25000
  eval_episodes: 4
  checkpoint_freq: 25000
evaluate:
  policies: [adaptive]
  episodes: 8
  seed: 15000
  no_plots: true
ray:
  cpus_per_trial: 1
  max_retries: 2
