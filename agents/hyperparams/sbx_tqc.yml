# SBX TQC (JAX, the [jax] extra: pip install -e ".[jax]") recipes for riser-gym in
# rl-baselines3-zoo's format (see ppo.yml for how to run them with train.py --recipe).
# Every hyperparameter is given: sbx_sac.yml's settings before its search (SB3 SAC's recipes carried
# over to SBX), and from scratch the step sizes and the discount that a recorded search found on the
# random task (sweeps/sbx_search.yaml, its best of 4 samples: 22.0 on its validation episodes
# against 33.9 with 3e-4, 3e-4 and 0.99 before it, sweeps/sbx_recipe_point.yaml;
# results/tuning/sbx_search/), with 10 quantiles per critic and each critic's top one dropped from
# the target (TQC's defaults are 25 and 2). At the searched steps, {10, 25} quantiles x {1, 2}
# dropped scored 22.2, 22.9, 22.0 and 23.4 (sweeps/sbx_tqc_quantiles.yaml,
# results/tuning/sbx_tqc_quantiles/; the last is the search's best trial rerun, 21.99 there: the
# differences are within a rerun's), and the quantile loss is pairwise, so 10 quantiles update
# about 1.5x faster than 25 (python benchmarks/training.py --recipe --algos sac sbx_tqc). The
# residual entries keep TQC's defaults (not searched).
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
  learning_rate: 1.05e-4
  qf_learning_rate: 1.14e-3
  buffer_size: 200000
  learning_starts: 0
  batch_size: 256
  tau: 0.005
  gamma: 0.98
  train_freq: 1
  gradient_steps: 2
  policy_delay: 1
  ent_coef: auto_0.01
  target_entropy: -3.0
  use_sde: true
  sde_sample_freq: 4
  top_quantiles_to_drop_per_net: 1
  policy_kwargs: "dict(net_arch=[64, 64], n_quantiles=10)"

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
  top_quantiles_to_drop_per_net: 2
  policy_kwargs: "dict(net_arch=[64, 64], n_quantiles=25)"

RiserVessel3DRandomResidual-v1:
  <<: *residual
