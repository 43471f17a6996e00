# A tiny sweep to check the machinery end to end in about a minute on 2 cores:
#   python sweep.py sweeps/tiny.yaml
# Two residual trials (PPO, SAC), 256 steps each on 30-step episodes, with hyperparameters
# that let both learn something in a few hundred steps (those of tests/agents/test_agents.py).
name: tiny
out: runs/sweeps/tiny
grid:
  algo: [ppo, sac]
train:
  env: RiserVessel3D-v1
  residual: true
  seed: 0
  timesteps: 256
  n_envs: 2
  eval_freq: 128
  eval_episodes: 2
  checkpoint_freq: 128
  env_kwargs: {max_episode_steps: 30}
  hp:
    ppo: {n_steps: 64, batch_size: 64, n_epochs: 2}
    sac: {learning_starts: 64, batch_size: 64, buffer_size: 2000}
evaluate:
  policies: [zero, pd, sgn, adaptive]
  episodes: 4
  seed: 20000          # held out: training seeds are < 10000, train.py's periodic evaluation uses 10000+
  no_plots: true
ray:
  cpus_per_trial: 1
  max_retries: 2
