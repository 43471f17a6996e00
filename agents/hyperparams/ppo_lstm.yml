# Recurrent PPO (sb3-contrib's RecurrentPPO, rl-zoo3's algo name ppo_lstm) for riser-gym, in
# rl-baselines3-zoo's format (see ppo.yml for how to run it with rl-zoo3 or train.py --recipe):
#   python train.py --algo ppo_lstm --env <id> --no-residual --recipe
# The agent sees the top end only (boundary sensing: a partially observed task); an LSTM before
# the actor's and the critic's MLPs gives it a memory of its own, where PPO's recipe has none.
# Each entry is PPO's recipe for that id (ppo.yml) with the LSTM added; what it scores:
# results/studies/ppo_search.md, "Partial observation".

RiserVessel3D-v1: &scratch
  n_envs: 64
  n_timesteps: 200000
  policy: MlpLstmPolicy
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
  policy_kwargs: "dict(log_std_init=-3.0, squash_output=True, net_arch=[64, 64], lstm_hidden_size=64, n_lstm_layers=1, shared_lstm=False)"

RiserVessel3DRandom-v1: &random
  <<: *scratch
  normalize: "{'norm_obs': True, 'norm_reward': True}"
  ent_coef: 0.001

RiserVessel3DResidual-v1:
  <<: *scratch
  n_timesteps: 1000000
  env_wrapper: null
  env_kwargs:
    alpha: 0.5
    base: adaptive

RiserVessel3DRandomResidual-v1:
  <<: *random
  n_timesteps: 1000000
  env_wrapper: null
  env_kwargs:
    alpha: 0.5
    base: adaptive
