# The benchmark's second budget on the random task: residual PPO trained 3x longer, 150000 env
# steps, x 3 seeds, with the correction low-passed (smoothing 0.9): without it the agent turns the
# random task's sensor noise into force changes that the rate cost charges (results/README.md).
# Scored like results.yaml on the same 20 held-out episodes (seeds 20000-20019).
#   python sweep.py sweeps/results_long.yaml
name: results_random_smooth
out: runs/sweeps/results_random_smooth
grid:
  env: [RiserVessel3DRandom-v1]
  algo: [ppo]
  residual: [true]
  seed: [0, 1, 2]
train:
  timesteps: 150000
  smoothing: 0.9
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
