# SBX CrossQ's critics' width on the two hard tasks of sweeps/sbx_crossq_hard.yaml, on its
# objective (8 validation episodes of the training split, seeds 15000-15007). The recipe's
# [64, 64] critics were chosen for speed (agents/hyperparams/sbx_crossq.yml: [256, 256] ran at
# 0.6x SB3 SAC's env steps/s, [64, 64] at 1.2x); CrossQ's authors scale the critics up, so this
# asks what the speed costs in cost at the suite's budget (1M env steps). The recipe's settings
# are pinned (train.hp), so the [64, 64] point stays the recipe's point after a recipe change:
#   python sweep.py sweeps/sbx_crossq_hard_width.yaml
# Its summary is in results/tuning/sbx_crossq_hard_width/ (docs/training.md says what it found).
name: sbx_crossq_hard_width
out: runs/sweeps/sbx_crossq_hard_width
grid:
  env: [RiserActuatorHard-v1, RiserHeaveHard-v2]
  hp.critic_net_arch: [[64, 64], [256, 256]]
train:
  algo: sbx_crossq
  residual: false
  recipe: true
  seed: 0
  eval_freq: 25000
  eval_episodes: 4
  checkpoint_freq: 25000
  hp:
    sbx_crossq: {learning_rate: 1.0e-3, qf_learning_rate: 1.0e-3, gamma: 0.99}
evaluate:
  policies: [adaptive]
  episodes: 8
  seed: 15000
  split: train
  no_plots: true
ray:
  cpus_per_trial: 1
  max_retries: 2
