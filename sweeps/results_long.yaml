# The benchmark's second budget on the nominal task: residual PPO (the best agent of
# sweeps/results.yaml) trained 3x longer, 150000 env steps, x 3 seeds; scored like results.yaml on
# the same 20 held-out episodes (seeds 20000-20019) against zero, PD, sgn, the adaptive law and
# adaptive + PD. The random task's long run is sweeps/results_random_smooth.yaml.
#   python sweep.py sweeps/results_long.yaml
name: results_long
out: runs/sweeps/results_long
grid:
  env: [RiserVessel3D-v1]
  algo: [ppo]
  residual: [true]
  seed: [0, 1, 2]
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
