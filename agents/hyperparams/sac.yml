# SAC training recipes for riser-gym in rl-baselines3-zoo's format (see ppo.yml for how to run
# them with rl-zoo3 or train.py --recipe). Every hyperparameter is given.
# n_timesteps counts agent steps: 100000 decisions of 1 s are 1M env steps. How the from-scratch
# recipe was found (each of its changes measured): results/studies/offpolicy_scratch.md.
# The residual entries are agents/config.py's defaults with a 10 % residual and 16 envs (results/README.md,
# "Residual SAC and TD3"): residual SAC changes the adaptive law little.

# From scratch: the parts of the PPO recipe that apply (1 s decisions, reward normalisation,
# quiet gSDE exploration resampled every 4 decisions), and four fixes for SAC, each measured:
# no uniform-random warm-up (learning_starts 0: SB3's warm-up episodes score ~21 000, 90x zero
# control), the entropy coefficient starting at 0.01 instead of SB3's 1 (the entropy bonus
# outweighed the task's normalised cost), the previous action observed (the rate cost depends
# on it), and the force bounded to 15 % of the limits (ActionScale 0.15; the good policies stay
# within 0.2-0.3 of them, and without the bound SAC's early critic-driven actions at the bounds
# crashed the riser on the random task; 0.15 was chosen against 0.1 and 0.25 on validation seeds).
# The 1 s decisions are held, not ramped as PPO's: trained ramped, SAC crashed in its first
# evaluations on both tasks (results/studies/offpolicy_scratch.md).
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
  learning_rate: 3.0e-4
  buffer_size: 200000
  learning_starts: 0
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 2
  ent_coef: auto_0.01
  target_entropy: -3.0
  use_sde: true
  sde_sample_freq: 4
  policy_kwargs: "dict(log_std_init=-3.0, net_arch=[64, 64])"

# Randomised plants: the same (observation normalisation made it worse: results/README.md).
RiserVessel3DRandom-v1:
  <<: *scratch

# Residual on the adaptive law: alpha 0.1, agents/config.py's defaults, 16 envs, 300k env steps.
# Measured on the random task (seed 0, 100k env steps, validation seeds 10000-10003, law 111.5):
# alpha 0.2 was worse than the law from the first validation (146-159; with the from-scratch
# recipe's quiet gSDE, entropy 0.01, no warm-up and reward normalisation: 256-561), 0.1 reached
# 101.8, 0.05 stayed at the law (106.8-112.7); at 0.1 the previous action observed (TD3's fix)
# made it drift away late (98-210). Held-out, 3 seeds: -11.5% +- 25.5% vs the law nominal, -7.1% +-
# 13.6% random; on the tuned PD (base: pd) +1.1% / +11.2% vs PD (results/studies/residual_offpolicy.md).
RiserVessel3DResidual-v1: &residual
  n_envs: 16
  n_timesteps: 300000
  policy: MlpPolicy
  normalize: false
  env_kwargs:
    alpha: 0.1
    base: adaptive
  learning_rate: 3.0e-4
  buffer_size: 200000
  learning_starts: 2000
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 2
  ent_coef: auto
  target_entropy: -3.0
  use_sde: false
  sde_sample_freq: -1
  policy_kwargs: "dict(log_std_init=-3.0, net_arch=[64, 64])"

RiserVessel3DRandomResidual-v1:
  <<: *residual
