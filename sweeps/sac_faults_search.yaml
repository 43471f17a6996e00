# Ray Tune search for SAC from scratch on the sensor-faults hard task, where its recipe fails
# (results/suite.md: 144.6 on the test split, above zero control's 108.5):
#   python sweep.py sweeps/sac_faults_search.yaml
# For each observation setting (the recipe's raw observation, or VecNormalize's running
# normalisation, which also clips the 1 m outliers and their backward-difference rates to 10
# std), a random search (seeded) of 5 samples of the recipe's 100000 decisions (1M env steps,
# the suite's budget) on the task's training split, every other setting from the recipe
# (train.py --recipe). Objective: the mean episode cost on 8 *validation* episodes of the
# training split, seeds 15000-15007 (never the held-out 20000+).
#   hp.learning_rate  Adam's step size (the recipe's 3e-4)
#   hp.gamma          the discount at 1 s decisions (the recipe's 0.99)
#   hp.log_std_init   gSDE's initial exploration (the recipe's -3)
# Writes runs/sweeps/sac_faults_search/best_config.json; the summary is committed under
# results/tuning/sac_faults_search/.
name: sac_faults_search
out: runs/sweeps/sac_faults_search
search:
  num_samples: 5
  seed: 0
  metric: score
  space:
    hp.learning_rate: {loguniform: [1.0e-4, 1.0e-3]}
    hp.gamma: {choice: [0.95, 0.98, 0.99]}
    hp.log_std_init: {uniform: [-4.0, -2.0]}
grid:
  algo: [sac]
  normalize: [false, true]
train:
  env: RiserSensorFaultsHard-v1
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
