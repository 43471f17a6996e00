# TQC's own settings on the random task: the quantiles per critic and how many of each critic's
# top quantiles the target drops (agents/hyperparams/sbx_tqc.yml: TQC's 25 and 2):
#   python sweep.py sweeps/sbx_tqc_quantiles.yaml
# The quantile loss is pairwise (each critic's n_quantiles against every kept target quantile),
# so the quantiles set most of TQC's update cost: python benchmarks/training.py --recipe --algos
# sac sbx_tqc measures the recipe's speed. A grid of {10, 25} quantiles x {1, 2} dropped, the
# recipe's 100000 decisions (1M env steps) on the random task's training split, with the step
# sizes and discount that sweeps/sbx_search.yaml found for TQC (train.hp) and every other setting
# from the recipe; the same objective as sbx_search (8 validation episodes, seeds 15000-15007). The summary is committed under results/tuning/sbx_tqc_quantiles/.
name: sbx_tqc_quantiles
out: runs/sweeps/sbx_tqc_quantiles
grid:
  algo: [sbx_tqc]
  hp.n_quantiles: [10, 25]
  hp.top_quantiles_to_drop_per_net: [1, 2]
train:
  env: RiserVessel3DRandom-v1
  residual: false
  recipe: true
  seed: 0
  eval_freq: 25000
  eval_episodes: 4
  checkpoint_freq: 25000
  hp:
    sbx_tqc: {learning_rate: 1.05e-4, qf_learning_rate: 1.14e-3, gamma: 0.98}
evaluate:
  policies: [adaptive]
  episodes: 8
  seed: 15000
  no_plots: true
ray:
  cpus_per_trial: 1
  max_retries: 2
