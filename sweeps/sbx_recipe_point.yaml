# The recipe point of sweeps/sbx_search.yaml: SBX SAC, TQC and CrossQ with their recipes as they were
# before the search (agents/hyperparams/sbx_*.yml, SB3 SAC's settings carried over), scored on the
# search's objective (8 validation episodes of the random task, seeds 15000-15007), so the search's
# samples are compared with where it started. The searched settings are pinned to
# their values before the search (train.hp), so the file keeps meaning that after the recipes
# change:
#   python sweep.py sweeps/sbx_recipe_point.yaml
name: sbx_recipe_point
out: runs/sweeps/sbx_recipe_point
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
  hp:
    sbx_sac: {learning_rate: 3.0e-4, qf_learning_rate: 3.0e-4, gamma: 0.99}
    sbx_tqc: {learning_rate: 3.0e-4, qf_learning_rate: 3.0e-4, gamma: 0.99, n_quantiles: 25, top_quantiles_to_drop_per_net: 2}
    sbx_crossq: {learning_rate: 1.0e-3, qf_learning_rate: 1.0e-3, gamma: 0.99}
evaluate:
  policies: [adaptive]
  episodes: 8
  seed: 15000
  no_plots: true
ray:
  cpus_per_trial: 1
  max_retries: 2
