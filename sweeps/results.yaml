# The benchmark's results: both tasks x {PPO, SAC} x {plain, residual on the adaptive law} x 3 seeds
# = 24 trials, each 50000 env steps with 8 envs in the batch, then scored on 20 held-out episodes
# (seeds 20000-20019; training seeds are 0-2 and train.py's periodic evaluation uses 10000+)
# against zero control, PD, the sgn law and the adaptive law.
#   python sweep.py sweeps/results.yaml                  # here: one trial per core
#   python sweep.py sweeps/results.yaml --address auto   # on a Ray cluster (shared filesystem for `out`)
# To train the residual agents with the Ray Tune search's best configs, run
# `python sweep.py sweeps/residual_search.yaml` first and uncomment `tuned:` (trial names stay the same,
# so use another --out for the tuned results).
name: results
out: runs/sweeps/results
# tuned: runs/sweeps/residual_search/best_config.json
grid:
  env: [RiserVessel3D-v1, RiserVessel3DRandom-v1]
  algo: [ppo, sac]
  residual: [false, true]
  seed: [0, 1, 2]
train:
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
