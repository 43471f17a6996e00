# SBX CrossQ (JAX, the [jax] extra: pip install -e ".[jax]") recipes for riser-gym in
# rl-baselines3-zoo's format (see ppo.yml for how to run them with train.py --recipe).
# Every hyperparameter is given: sbx_sac.yml's settings before its search (SB3 SAC's recipes
# carried over to SBX) with CrossQ's own update (no target networks, so no tau; the actor updated
# every 3 critic updates and a step size of 1e-3, SBX's defaults), which a recorded search on the
# random task kept (sweeps/sbx_search.yaml: its best of 4 samples of the step sizes and the
# discount scored 22.5 on the validation episodes, these settings 21.6:
# sweeps/sbx_recipe_point.yaml; results/tuning/sbx_search/), and networks sized
# for speed on this task: SB3 SAC's [64, 64] for the actor and the critics. CrossQ's defaults
# ([256, 256] actor, [1024, 1024] critics) ran at 14 agent steps/s on 8 envs against SB3 SAC's 63
# (issue 33's probe); with [256, 256] critics it still ran at 0.6x SB3 SAC's env steps/s, with
# [128, 128] at 1.1x, with [64, 64] at 1.2x (the best of two runs each, taking turns, on 2 cores
# under a load average of ~20; python benchmarks/training.py --recipe --algos sac sbx_crossq
# gives the figures of the day).
RiserVessel3D-v1: &scratch
  n_envs: 8
  n_timesteps: 100000
  policy: MlpPolicy
  normalize: "{'norm_obs': False, 'norm_reward': True}"
  env_wrapper:
    - riser_gym.wrappers.ActionRepeat:
        repeat: 10
    - riser_gym.wrappers.ActionScale:
        scale: 0.15
    - riser_gym.wrappers.PreviousAction
  learning_rate: 1.0e-3
  qf_learning_rate: 1.0e-3
  buffer_size: 200000
  learning_starts: 0
  batch_size: 256
  gamma: 0.99
  train_freq: 1
  gradient_steps: 2
  policy_delay: 3
  ent_coef: auto_0.01
  target_entropy: -3.0
  use_sde: true
  sde_sample_freq: 4
  policy_kwargs: "dict(net_arch={'pi': [64, 64], 'qf': [64, 64]})"

RiserVessel3DRandom-v1:
  <<: *scratch

# Residual on the adaptive law: sac.yml's residual entry (alpha 0.1, 16 envs, 300k env steps).
RiserVessel3DResidual-v1: &residual
  n_envs: 16
  n_timesteps: 300000
  policy: MlpPolicy
  normalize: false
  env_kwargs:
    alpha: 0.1
    base: adaptive
  learning_rate: 1.0e-3
  qf_learning_rate: 1.0e-3
  buffer_size: 200000
  learning_starts: 2000
  batch_size: 256
  gamma: 0.99
  train_freq: 1
  gradient_steps: 2
  policy_delay: 3
  ent_coef: auto
  target_entropy: -3.0
  use_sde: false
  sde_sample_freq: -1
  policy_kwargs: "dict(net_arch={'pi': [64, 64], 'qf': [64, 64]})"

RiserVessel3DRandomResidual-v1:
  <<: *residual
