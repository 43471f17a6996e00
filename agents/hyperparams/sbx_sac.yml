# SBX SAC (JAX, the [jax] extra: pip install -e ".[jax]") recipes for riser-gym in
# rl-baselines3-zoo's format (see ppo.yml for how to run them with train.py --recipe).
# Every hyperparameter is given: SB3 SAC's recipes (sac.yml, each of their choices measured with
# SB3's SAC) carried over, less what SBX does not have, and from scratch the step sizes and the
# discount that a recorded search found on the random task (sweeps/sbx_search.yaml, its best of 4
# samples, rounded to two digits; results/tuning/sbx_search/: 21.7 on its validation episodes
# against 33.2 with 3e-4, 3e-4 and 0.99 before it, sweeps/sbx_recipe_point.yaml). SBX's actor learns
# its log std as an output of the network (no log_std_init: sac.yml's quiet -3 start has no
# counterpart), and its use_sde holds the exploration noise for sde_sample_freq decisions instead
# of drawing a state-dependent noise matrix.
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
  learning_rate: 5.1e-4
  qf_learning_rate: 1.6e-3
  buffer_size: 200000
  learning_starts: 0
  batch_size: 256
  tau: 0.005
  gamma: 0.995
  train_freq: 1
  gradient_steps: 2
  policy_delay: 1
  ent_coef: auto_0.01
  target_entropy: -3.0
  use_sde: true
  sde_sample_freq: 4
  policy_kwargs: "dict(net_arch=[64, 64])"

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
  learning_rate: 3.0e-4
  qf_learning_rate: 3.0e-4
  buffer_size: 200000
  learning_starts: 2000
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 2
  policy_delay: 1
  ent_coef: auto
  target_entropy: -3.0
  use_sde: false
  sde_sample_freq: -1
  policy_kwargs: "dict(net_arch=[64, 64])"

RiserVessel3DRandomResidual-v1:
  <<: *residual
