# TD3 training recipes for riser-gym in rl-baselines3-zoo's format (see ppo.yml for how to run
# them with rl-zoo3 or train.py --recipe). Every hyperparameter is given.
# From scratch: 1 s decisions, reward normalisation, Gaussian exploration std 0.05, and the
# force bounded to 15 % of the limits (ActionScale 0.15, SAC's bound): without the bound TD3
# crashed from its first evaluation (results/studies/offpolicy_scratch.md). SAC's other
# fixes (no warm-up, the previous action observed, learning rate 3e-4) made TD3 worse with the
# bound (validation 94.8 against 48.2, seed 0). 100000 decisions of 1 s are 1M env steps.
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

# Residual on the adaptive law: alpha 0.1, the previous action observed (the rate cost depends
# on it), the actor updated every 8 critic updates (policy_delay 8), agents/config.py's other TD3
# defaults, 16 envs, 300k env steps. Measured on the random task (seed 0, 100k env steps,
# validation seeds 10000-10003, law 111.5; results/studies/residual_offpolicy/probes/): with the
# defaults the deterministic actor runs to its bounds (at alpha 0.05, |c| > 0.9 on 50-86 % of the
# steps per axis), a near-constant push that makes the law worse (alpha 0.2: 393-659; 0.1:
# 187-230; 0.05: 178-200; at 0.1, lr 1e-4: 189-515, exploration std 0.5: 154-233); with the
# previous action observed: 117-157 (still at the bounds); with policy_delay 8 too: 88.5-131,
# 92.9 at 100k, and no step at the bounds. Held-out, 3 seeds: -28.0% +- 15.7% vs the law nominal,
# +15.3% +- 57.8% random; on the tuned PD (base: pd) +1.2% / +27.3% vs PD (results/studies/residual_offpolicy.md).
RiserVessel3DResidual-v1: &residual
  n_envs: 16
  n_timesteps: 300000
  policy: MlpPolicy
  normalize: false
  env_kwargs:
    alpha: 0.1
    base: adaptive
  env_wrapper:
    - riser_gym.wrappers.PreviousAction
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
  policy_delay: 8
  policy_kwargs: "dict(net_arch=[64, 64])"

RiserVessel3DRandomResidual-v1:
  <<: *residual
