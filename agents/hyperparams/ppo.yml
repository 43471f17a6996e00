# PPO training recipes for riser-gym, one entry per registered id, in rl-baselines3-zoo's format:
#   python -m rl_zoo3.train --algo ppo --env RiserVessel3D-v1 --gym-packages riser_gym \
#       --conf-file agents/hyperparams/ppo.yml
# and train.py reads the same entries: python train.py --algo ppo --env <id> --no-residual --recipe
# (a residual agent, train.py --residual --recipe, takes the entry of the task's residual id).
# Every hyperparameter is given (rl-zoo3 fills the rest from SB3's defaults, which differ from
# agents/config.py's). n_timesteps counts agent steps: with ActionRepeat 10, 200000 decisions of
# 1 s are 2M env steps of 0.1 s. How each setting was found, and what else was tried:
# results/studies/ppo_divergence.md and results/studies/decision_interval.md.
# Not expressible here: train.py --recipe also zeroes the action head (the untrained agent is zero
# control, or the base law); under rl-zoo3, SB3's orthogonal init (gain 0.01) of PPO's head is
# close to it.

# From scratch, nominal plant. 1 s decisions, each ramped in linearly from the previous one over
# its 10 periods (ramp: a held step pays its whole change in one period's rate cost; measured in
# results/studies/decision_interval.md, "The held step"). Held-out results: results/benchmark.md, ppo_scratch.
RiserVessel3D-v1: &scratch
  n_envs: 64
  n_timesteps: 200000
  policy: MlpPolicy
  normalize: "{'norm_obs': False, 'norm_reward': True}"
  env_wrapper:
    - riser_gym.wrappers.ActionRepeat:
        repeat: 10
        ramp: true
  learning_rate: 1.0e-4
  n_steps: 256
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  use_sde: true
  sde_sample_freq: 4
  policy_kwargs: "dict(log_std_init=-3.0, squash_output=True, net_arch=[64, 64])"

# From scratch, randomised plants. The observations are normalised too: the random task's
# initial slope rates reach 40 observation units.
RiserVessel3DRandom-v1: &random
  <<: *scratch
  normalize: "{'norm_obs': True, 'norm_reward': True}"
  ent_coef: 0.001

# Residual on the adaptive law (no action repeat: the law acts every 0.1 s period), nominal plant:
# the from-scratch recipe with a longer horizon, gamma 0.999 and GAE lambda 0.99 (the residual
# decides every 0.1 s, so 0.99 sees about 10 s ahead, against modes of 36 s and 139 s), 2M env
# steps: -30.3% +- 6.7% vs the law (5 seeds, held-out), chattering 1.9e5 against the law's 1.1e5.
# With gamma 0.99 it reached -11.9% +- 6.3% vs the law at 1M (3 seeds) and -14.0% +- 4.7%
# at 2M (5 seeds); results/studies/residual_ppo.md.
RiserVessel3DResidual-v1:
  <<: *scratch
  n_timesteps: 2000000
  env_wrapper: null
  gamma: 0.999
  gae_lambda: 0.99
  env_kwargs:
    alpha: 0.5
    base: adaptive

# Residual on the adaptive law, randomised plants: gamma 0.99 (0.999 with lambda 0.99 was worse
# here: best validation 111.8 by 1.2M against 81.1), 2M env steps: -39.4% +- 4.7% (5 seeds);
# -29.6% +- 15.1% at 1M (3 seeds).
RiserVessel3DRandomResidual-v1:
  <<: *random
  n_timesteps: 2000000
  env_wrapper: null
  env_kwargs:
    alpha: 0.5
    base: adaptive
