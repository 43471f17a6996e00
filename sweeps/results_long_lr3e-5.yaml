# Residual PPO on the nominal task, 150000 env steps x 3 seeds, with a 3x lower learning rate
# (3e-5): at the default 1e-4 PPO finds its best policy by ~20000 steps and then drifts away
# from it (results/README.md). Scored like results.yaml.
#   python sweep.py sweeps/results_long_lr3e-5.yaml
name: results_long_lr3e-5
out: runs/sweeps/results_long_lr3e-5
grid:
  env: [RiserVessel3D-v1]
  algo: [ppo]
  residual: [true]
  seed: [0, 1, 2]
  hp.learning_rate: [3.0e-5]
train:
  timesteps: 150000
  n_envs: 8
  eval_freq: 5000
  eval_episodes: 4
  checkpoint_freq: 10000
evaluate:
  policies: [zero, pd, sgn, adaptive, adaptive_pd]
  episodes: 20
  seed: 20000
ray:
  cpus_per_trial: 1
  max_retries: 3
