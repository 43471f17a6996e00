# TD3 training recipes for riser-gym in rl-baselines3-zoo's format (see ppo.yml for how to run
# them with rl-zoo3 or train.py --recipe). Every hyperparameter is given.
# NOT a working recipe: TD3 from scratch crashes from its first evaluation with these settings
# (results/README.md, "SAC and TD3 from scratch"). 30000 decisions of 1 s are 300k env steps.
RiserVessel3D-v1: &scratch
  n_envs: 8
  n_timesteps: 30000
  policy: MlpPolicy
  normalize: "{'norm_obs': False, 'norm_reward': True}"
  env_wrapper:
    - riser_gym.wrappers.ActionRepeat:
        repeat: 10
  learning_rate: 1.0e-3
  buffer_size: 200000
  learning_starts: 1000
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 2
  noise_type: normal
  noise_std: 0.05
  target_policy_noise: 0.2
  target_noise_clip: 0.5
  policy_delay: 2
  policy_kwargs: "dict(net_arch=[64, 64])"

RiserVessel3DRandom-v1:
  <<: *scratch
  normalize: "{'norm_obs': True, 'norm_reward': True}"

# Residual on the adaptive law: agents/config.py's TD3 defaults, alpha 0.2, 300k env steps.
RiserVessel3DResidual-v1: &residual
  n_envs: 8
  n_timesteps: 300000
  policy: MlpPolicy
  normalize: false
  env_kwargs:
    alpha: 0.2
    base: adaptive
  learning_rate: 1.0e-3
  buffer_size: 200000
  learning_starts: 2000
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 2
  noise_type: normal
  noise_std: 0.1
  target_policy_noise: 0.2
  target_noise_clip: 0.5
  policy_delay: 2
  policy_kwargs: "dict(net_arch=[64, 64])"

RiserVessel3DRandomResidual-v1:
  <<: *residual
