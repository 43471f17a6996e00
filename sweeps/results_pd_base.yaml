# Residual PPO on top of the tuned PD instead of the adaptive law (the first thing results/README.md
# names to close the gap to PD): both tasks x correction smoothing {none, 0.9} x 3 seeds, 50000 env
# steps; scored like results.yaml on the same 20 held-out episodes (seeds 20000-20019).
#   python sweep.py sweeps/results_pd_base.yaml
name: results_pd_base
out: runs/sweeps/results_pd_base
grid:
  env: [RiserVessel3D-v1, RiserVessel3DRandom-v1]
  algo: [ppo]
  residual: [true]
  smoothing: [0.0, 0.9]
  seed: [0, 1, 2]
train:
  base: pd
  timesteps: 50000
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
