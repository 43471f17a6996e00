# Ray Tune search for SBX CrossQ from scratch on the two hard tasks where it is the strongest
# learner at 1M env steps (actuator hard and heave v2, docs/suite.md), around its recipe
# (agents/hyperparams/sbx_crossq.yml, which the random task's search kept: sweeps/sbx_search.yaml):
#   python sweep.py sweeps/sbx_crossq_hard.yaml
# For each task, a random search (seeded) of 4 samples of the recipe's 100000 decisions (1M env
# steps, the suite's budget) on the task's training split, every other setting from the recipe
# (train.py --recipe). Objective: the mean episode cost on 8 *validation* episodes of the
# training split, seeds 15000-15007 (never the held-out test split or its seeds, 20000+).
#   hp.learning_rate  Adam's step size for the actor (the recipe's 1e-3)
#   hp.qf_learning_rate  the critics' step size, searched with the actor's
#   hp.gamma          the discount at 1 s decisions (the recipe's 0.99)
# The critics' width is sweeps/sbx_crossq_hard_width.yaml, whose [64, 64] point is the recipe's,
# on the same objective. Writes runs/sweeps/sbx_crossq_hard/best_config.json; the summary is
# committed under results/tuning/sbx_crossq_hard/.
name: sbx_crossq_hard
out: runs/sweeps/sbx_crossq_hard
search:
  num_samples: 4
  seed: 0
  metric: score
  space:
    hp.learning_rate: {loguniform: [1.0e-4, 2.0e-3]}
    hp.qf_learning_rate: {loguniform: [1.0e-4, 2.0e-3]}
    hp.gamma: {choice: [0.98, 0.99, 0.995]}
grid:
  env: [RiserActuatorHard-v1, RiserHeaveHard-v2]
train:
  algo: sbx_crossq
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
  split: train
  no_plots: true
ray:
  cpus_per_trial: 1
  max_retries: 2
