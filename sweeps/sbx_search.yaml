# Ray Tune search for SBX's SAC, TQC and CrossQ from scratch on the random task, around their
# recipes (agents/hyperparams/sbx_*.yml, SB3 SAC's settings carried over):
#   python sweep.py sweeps/sbx_search.yaml
# For each algorithm, a random search (seeded) of 4 samples of the recipe's 100000 decisions (1M
# env steps, the suite's budget) on the random task's training split, every other setting from
# the recipe (train.py --recipe). Objective: the mean episode cost on 8 *validation* episodes,
# seeds 15000-15007 (never the held-out test episodes, 20000+).
#   hp.learning_rate  Adam's step size for the actor (the recipes' 3e-4; CrossQ's 1e-3)
#   hp.qf_learning_rate  the critics' step size, searched with the actor's
#   hp.gamma          the discount at 1 s decisions (the recipes' 0.99)
# TQC's quantiles, its own setting and most of its update's cost, are sweeps/sbx_tqc_quantiles.yaml.
# Writes runs/sweeps/sbx_search/best_config.json; the summary is committed under
# results/tuning/sbx_search/.
name: sbx_search
out: runs/sweeps/sbx_search
search:
  num_samples: 4
  seed: 0
  metric: score
  space:
    hp.learning_rate: {loguniform: [1.0e-4, 2.0e-3]}
    hp.qf_learning_rate: {loguniform: [1.0e-4, 2.0e-3]}
    hp.gamma: {choice: [0.98, 0.99, 0.995]}
grid:
  algo: [sbx_sac, sbx_tqc, sbx_crossq]
train:
  env: RiserVessel3DRandom-v1
  residual: false
  recipe: true
  seed: 0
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
