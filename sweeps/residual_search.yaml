# Ray Tune search for the residual agents (PPO and SAC on the adaptive law), nominal task.
#   python sweep.py sweeps/residual_search.yaml
# Random search (seeded) over three parameters, 6 samples per algorithm = 12 trials of 20000 steps.
# Objective: the agent's mean episode cost (minimised) from evaluate.py on 8 *validation* episodes,
# seeds 15000-15007: disjoint from training (< 10000), from train.py's periodic evaluation that picks
# best_model.zip (10000-10003) and from the results' held-out test seeds (20000+), so the test
# scores stay unbiased by the search.
#   alpha             residual size, a fraction of the force limits: a bigger residual can do more,
#                     and harm more, around the adaptive law's 21 % peak force
#   hp.learning_rate  both algorithms' Adam step size
#   hp.log_std_init   the initial exploration noise of the Gaussian policy (log of the std,
#                     in action units; the defaults are -1 for PPO and -3 for SAC)
# Writes runs/sweeps/residual_search/best_config.json: the best (alpha, learning_rate, log_std_init)
# per algorithm, which sweeps/results.yaml reads through its `tuned:` key.
name: residual_search
out: runs/sweeps/residual_search
search:
  num_samples: 6
  seed: 0
  metric: score
  space:
    alpha: {uniform: [0.05, 0.5]}
    hp.learning_rate: {loguniform: [3.0e-5, 1.0e-3]}
    hp.log_std_init: {uniform: [-3.0, -0.5]}
grid:
  algo: [ppo, sac]
train:
  env: RiserVessel3D-v1
  residual: true
  seed: 0
  timesteps: 20000
  n_envs: 8
  eval_freq: 5000
  eval_episodes: 4
  checkpoint_freq: 5000
evaluate:
  policies: [adaptive]
  episodes: 8
  seed: 15000
  no_plots: true
ray:
  cpus_per_trial: 1
  max_retries: 2
