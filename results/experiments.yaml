# The results manifest: every experiment family whose models are committed under results/models/.
# results/reproduce.py reads it to evaluate the models, results/aggregate.py to name and order the
# rows of benchmark.md, legacy.md and the README's headline, and results/learning_curves.py to draw
# the curves. A row's budget, algorithm and recipe are read from the models' own config.json
# (apg.json), never written here.
#
# Each entry (its key is the run-directory stem: a model lives in models/<env>_<id>_s<seed>/):
#   label:   what the row is, for a reader of the tables
#   method:  the headline groups rows by method; each method's current row is its headline row
#   envs:    the task id each model family was trained on -> its training seeds
#   status:  current (the method's recipe), ablation (kept for comparison) or legacy (-v0 era);
#            one status for all envs, or one per env
#   train:   the command that trained a seed ({env}, {seed}; results/*.sh or agents.apg), or one
#            per env; runs land under runs/ and are copied to models/<env>_<id>_s<seed>/
#   curves:  validation (evaluations.json, results/learning_curves.py) or apg (curve.json)
#   study:   the page under results/studies/ that measured it

evaluation:
  tasks: {nominal: RiserVessel3D-v1, random: RiserVessel3DRandom-v1}
  # episodes and seeds: the held-out test episodes of riser_gym.protocol (TEST_SEED, TEST_EPISODES);
  # validation (model selection) used 10000+ and 15000+
  reference: adaptive
  # the time traces of evaluate.py (traces.png): baselines and, for a trained policy, <id>_s<seed>
  trace: [zero, pd, adaptive, lqg, ppo_residual_s0]

# The baselines (names: baselines/registry.py); headline: in the README's table.
baselines:
  zero: {headline: true}
  pd: {headline: true}
  sgn: {headline: false}
  adaptive: {headline: true}
  adaptive_pd: {headline: false}
  lqg: {headline: true}
  adaptive_kf: {headline: false}
  sgn_kf: {headline: false}
  pd_kf: {headline: false}

experiments:
  ppo_scratch:
    label: PPO from scratch, the recipe (1 s decisions ramped in)
    method: PPO from scratch
    envs: {RiserVessel3D-v1: [0, 1, 2, 3, 4], RiserVessel3DRandom-v1: [0, 1, 2, 3, 4]}
    status: current
    train: RAMP=1 bash results/scratch_ppo.sh {env} {seed}
    curves: validation
    study: studies/decision_interval.md
  ppo_scratch_hold:
    label: PPO from scratch, the recipe with held decisions (before the ramp)
    method: PPO from scratch
    envs: {RiserVessel3D-v1: [0, 1, 2, 3, 4], RiserVessel3DRandom-v1: [0, 1, 2, 3, 4]}
    status: ablation
    train: RAMP=0 bash results/scratch_ppo.sh {env} {seed}
    curves: validation
    study: studies/ppo_divergence.md
  sac_scratch:
    label: SAC from scratch, the recipe (force bounded to 15 % of the limits)
    method: SAC from scratch
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: current
    train: bash results/scratch_offpolicy.sh sac {env} {seed}
    curves: validation
    study: studies/offpolicy_scratch.md
  sac_scratch_unbounded:
    label: SAC from scratch, the recipe before the force bound
    method: SAC from scratch
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0]}
    status: ablation
    train: git checkout a0a8f3f && STEPS=30000 bash results/scratch_offpolicy.sh sac {env} {seed}
    curves: validation
    study: studies/offpolicy_scratch.md
  td3_scratch:
    label: TD3 from scratch, SAC's fixes and the force bound
    method: TD3 from scratch
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: current
    train: bash results/scratch_offpolicy.sh td3 {env} {seed}
    curves: validation
    study: studies/offpolicy_scratch.md
  ppo_lstm_scratch:
    label: recurrent PPO (LSTM) from scratch, PPO's recipe
    method: recurrent PPO from scratch
    envs: {RiserVessel3DRandom-v1: [0, 1]}
    status: current
    train: >-
      python train.py --algo ppo_lstm --no-residual --env {env} --recipe --eval-freq 25000 --eval-episodes 4
      --checkpoint-freq 25000 --seed {seed} --out runs/ppo_lstm/{env}_ppo_lstm_scratch_s{seed} --no-progress
    curves: validation
    study: studies/ppo_search.md
  ppo_residual_horizon_2M:
    label: residual PPO on the adaptive law, the nominal recipe (gamma 0.999, GAE lambda 0.99)
    method: residual PPO
    envs: {RiserVessel3D-v1: [0, 1, 2, 3, 4]}
    status: current
    train: bash results/residual_ppo.sh {env} {seed}
    curves: validation
    study: studies/residual_ppo.md
  ppo_residual_recipe_2M:
    label: residual PPO on the adaptive law, gamma 0.99 (the random task's recipe)
    method: residual PPO
    envs: {RiserVessel3D-v1: [0, 1, 2, 3, 4], RiserVessel3DRandom-v1: [0, 1, 2, 3, 4]}
    status: {RiserVessel3D-v1: ablation, RiserVessel3DRandom-v1: current}
    train:
      RiserVessel3D-v1: HP="gamma=0.99 gae_lambda=0.95" bash results/residual_ppo.sh {env} {seed}
      RiserVessel3DRandom-v1: bash results/residual_ppo.sh {env} {seed}
    curves: validation
    study: studies/residual_ppo.md
  ppo_residual_recipe_1M:
    label: residual PPO on the adaptive law, gamma 0.99, half the budget
    method: residual PPO
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: ablation
    train: STEPS=1000000 HP="gamma=0.99 gae_lambda=0.95" bash results/residual_ppo.sh {env} {seed}
    curves: validation
    study: studies/residual_ppo.md
  ppo_residual_recipe_2M_on_pd:
    label: residual PPO on the tuned PD, gamma 0.99
    method: residual PPO
    envs: {RiserVessel3D-v1: [0, 1, 2, 3, 4], RiserVessel3DRandom-v1: [0, 1, 2, 3, 4]}
    status: ablation
    train: BASE=pd HP="gamma=0.99 gae_lambda=0.95" bash results/residual_ppo.sh {env} {seed}
    curves: validation
    study: studies/residual_ppo.md
  sac_residual_recipe:
    label: residual SAC on the adaptive law, the recipe (alpha 0.1)
    method: residual SAC
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: current
    train: bash results/residual_offpolicy.sh sac {env} {seed}
    curves: validation
    study: studies/residual_offpolicy.md
  sac_residual_recipe_on_pd:
    label: residual SAC on the tuned PD, the recipe (alpha 0.1)
    method: residual SAC
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: ablation
    train: BASE=pd bash results/residual_offpolicy.sh sac {env} {seed}
    curves: validation
    study: studies/residual_offpolicy.md
  td3_residual_recipe:
    label: residual TD3 on the adaptive law, the recipe (alpha 0.1, policy delay 8)
    method: residual TD3
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: current
    train: bash results/residual_offpolicy.sh td3 {env} {seed}
    curves: validation
    study: studies/residual_offpolicy.md
  td3_residual_recipe_on_pd:
    label: residual TD3 on the tuned PD, the recipe (alpha 0.1, policy delay 8)
    method: residual TD3
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: ablation
    train: BASE=pd bash results/residual_offpolicy.sh td3 {env} {seed}
    curves: validation
    study: studies/residual_offpolicy.md
  apg:
    label: "APG: an MLP trained through the differentiable model"
    method: APG from scratch
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: ablation
    train: python -m agents.apg --env {env} --seed {seed} --iterations 400 --out runs/apg/{env}_apg_s{seed}
    curves: apg
    study: studies/apg.md
  apg_residual_rate50:
    label: APG residual on the adaptive law (alpha 0.5), rate cost x50 in training (the nominal setting)
    method: residual APG
    envs: {RiserVessel3D-v1: [0, 1, 2]}
    status: current
    train: >-
      python -m agents.apg --env {env} --seed {seed} --iterations 400 --residual-alpha 0.5 --rate-penalty 50
      --out runs/apg/{env}_apg_residual_rate50_s{seed}
    curves: apg
    study: studies/apg.md
  apg_residual:
    label: APG residual on the adaptive law (alpha 0.5), the task's cost (the random task's setting)
    method: residual APG
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: {RiserVessel3D-v1: ablation, RiserVessel3DRandom-v1: current}
    train: >-
      python -m agents.apg --env {env} --seed {seed} --iterations 400 --residual-alpha 0.5
      --out runs/apg/{env}_apg_residual_s{seed}
    curves: apg
    study: studies/apg.md
  apg_residual_on_pd:
    label: APG residual on the tuned PD (through the law), 5 s windows
    method: residual APG
    envs: {RiserVessel3DRandom-v1: [0]}
    status: ablation
    train: >-
      python -m agents.apg --env {env} --seed {seed} --iterations 400 --residual-alpha 0.5 --base pd
      --out runs/apg/{env}_apg_residual_on_pd_s{seed}
    study: studies/apg.md
  apg_residual_on_pd_w200:
    label: APG residual on the tuned PD (through the law), 20 s windows
    method: residual APG
    envs: {RiserVessel3DRandom-v1: [0, 1, 2]}
    status: ablation
    train: >-
      python -m agents.apg --env {env} --seed {seed} --iterations 150 --window 200 --residual-alpha 0.5 --base pd
      --out runs/apg/{env}_apg_residual_on_pd_w200_s{seed}
    curves: apg
    study: studies/apg.md
  apg_residual_on_pd_w500:
    label: APG residual on the tuned PD (through the law), 50 s windows
    method: residual APG
    envs: {RiserVessel3DRandom-v1: [0]}
    status: ablation
    train: >-
      python -m agents.apg --env {env} --seed {seed} --iterations 80 --window 500 --residual-alpha 0.5 --base pd
      --out runs/apg/{env}_apg_residual_on_pd_w500_s{seed}
    study: studies/apg.md
  apg_residual_on_lqg:
    label: APG residual on LQG (the law held constant), 5 s windows
    method: residual APG
    envs: {RiserVessel3DRandom-v1: [0]}
    status: ablation
    train: >-
      python -m agents.apg --env {env} --seed {seed} --iterations 400 --residual-alpha 0.5 --base lqg
      --out runs/apg/{env}_apg_residual_on_lqg_s{seed}
    study: studies/apg.md
  # The -v0 era (issue 10's first sweeps; a crash was not yet charged the limit's cost): 50-150k
  # env steps, trained by `python sweep.py sweeps/<file>.yaml`, then `bash results/collect.sh`.
  ppo_plain:
    label: PPO from scratch, library defaults
    method: PPO from scratch
    envs: {RiserVessel3D-v0: [0, 1, 2], RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: python sweep.py sweeps/results.yaml
  sac_plain:
    label: SAC from scratch, library defaults
    method: SAC from scratch
    envs: {RiserVessel3D-v0: [0, 1, 2], RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: python sweep.py sweeps/results.yaml
  sac_residual:
    label: residual SAC on the adaptive law (alpha 0.2)
    method: residual SAC
    envs: {RiserVessel3D-v0: [0, 1, 2], RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: python sweep.py sweeps/results.yaml
  ppo_residual:
    label: residual PPO on the adaptive law (alpha 0.5)
    method: residual PPO
    envs: {RiserVessel3D-v0: [0, 1, 2], RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: python sweep.py sweeps/results.yaml
  ppo_residual_150k:
    label: residual PPO on the adaptive law, 3x the budget
    method: residual PPO
    envs: {RiserVessel3D-v0: [0, 1, 2]}
    status: legacy
    train: python sweep.py sweeps/results_long.yaml
  ppo_residual_lr3e-5_150k:
    label: residual PPO on the adaptive law, lr 3e-5, 3x the budget
    method: residual PPO
    envs: {RiserVessel3D-v0: [0, 1, 2]}
    status: legacy
    train: python sweep.py sweeps/results_long_lr3e-5.yaml
  ppo_residual_smooth_150k:
    label: residual PPO on the adaptive law, smoothing 0.9, 3x the budget
    method: residual PPO
    envs: {RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: python sweep.py sweeps/results_random_smooth.yaml
  ppo_residual_on_pd:
    label: residual PPO on the tuned PD
    method: residual PPO
    envs: {RiserVessel3D-v0: [0, 1, 2], RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: python sweep.py sweeps/results_pd_base.yaml
  ppo_residual_smooth_on_pd:
    label: residual PPO on the tuned PD, smoothing 0.9
    method: residual PPO
    envs: {RiserVessel3D-v0: [0, 1, 2], RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: python sweep.py sweeps/results_pd_base.yaml

# The task suite's trained families (riser_gym.suite(); results/suite.py scores them on each task's
# test split, results/suite.md). Each is trained on the task's training split by
# results/suite_train.sh, selected on validation seeds of that split.
suite:
  suite_ppo_scratch:
    label: PPO from scratch (the random task's recipe, 1 s decisions ramped in), 1M env steps
    method: PPO from scratch
    envs:
      RiserVIVHard-v1: [0, 1, 2]
      RiserActuatorHard-v1: [0, 1, 2]
      RiserSensorFaultsHard-v1: [0, 1, 2]
      RiserHeaveHard-v1: [0, 1, 2]
    status: current
    train: bash results/suite_train.sh ppo_scratch {env} {seed}
    curves: validation
  suite_ppo_scratch_2m:
    label: PPO from scratch as suite_ppo_scratch, 2M env steps (the recipe's budget on the base tasks)
    method: PPO from scratch
    envs: {RiserHeaveHard-v1: [0, 1, 2]}
    status: ablation
    train: STEPS=2000000 bash results/suite_train.sh ppo_scratch {env} {seed}
    curves: validation
  suite_ppo_scratch_4m:
    label: PPO from scratch as suite_ppo_scratch, 4M env steps
    method: PPO from scratch
    envs:
      RiserVIVHard-v1: [0, 1, 2]
      RiserActuatorHard-v1: [0, 1, 2]
      RiserSensorFaultsHard-v1: [0, 1, 2]
      RiserHeaveHard-v1: [0, 1, 2]
    status: ablation
    train: STEPS=4000000 bash results/suite_train.sh ppo_scratch {env} {seed}
    curves: validation
  suite_ppo_scratch_history_4m:
    label: PPO from scratch as suite_ppo_scratch_4m observing its previous decision and a stack of its last 4 observations, 4M env steps
    method: PPO from scratch
    envs: {RiserActuatorHard-v1: [0, 1, 2]}
    status: ablation
    train: STEPS=4000000 bash results/suite_train.sh ppo_scratch_history {env} {seed}
    curves: validation
  suite_ppo_scratch_8m:
    label: PPO from scratch as suite_ppo_scratch, 8M env steps
    method: PPO from scratch
    envs: {RiserHeaveHard-v1: [0, 1, 2], RiserActuatorHard-v1: [0, 1, 2], RiserVIVHard-v1: [0, 1, 2], RiserSensorFaultsHard-v1: [0, 1, 2]}
    status: ablation
    train: STEPS=8000000 bash results/suite_train.sh ppo_scratch {env} {seed}
    curves: validation
  suite_ppo_scratch_16m:
    label: PPO from scratch as suite_ppo_scratch, 16M env steps
    method: PPO from scratch
    envs: {RiserSensorFaultsHard-v1: [0, 1, 2]}
    status: ablation
    train: STEPS=16000000 bash results/suite_train.sh ppo_scratch {env} {seed}
    curves: validation
  suite_sac_scratch:
    label: SAC from scratch (the random task's recipe, 1 s decisions, force bounded to 15 % of the limits), 1M env steps
    method: SAC from scratch
    envs:
      RiserVIVHard-v1: [0, 1, 2]
      RiserActuatorHard-v1: [0, 1, 2]
      RiserSensorFaultsHard-v1: [0, 1, 2]
      RiserHeaveHard-v1: [0, 1, 2]
    status: current
    train: bash results/suite_train.sh sac_scratch {env} {seed}
    curves: validation
  suite_sac_scratch_nosde:
    label: SAC from scratch as suite_sac_scratch with Gaussian exploration instead of gSDE (use_sde False), 1M env steps
    method: SAC from scratch
    envs: {RiserSensorFaultsHard-v1: [0]}
    status: ablation
    train: bash results/suite_train.sh sac_scratch_nosde {env} {seed}
    curves: validation
  suite_apg:
    label: APG from scratch (truncated BPTT through the torch model, 64 episodes x 50-period windows, 313 updates), 1M env steps
    method: APG from scratch
    envs:
      RiserVIVHard-v1: [0, 1, 2]
      RiserActuatorHard-v1: [0, 1, 2]
      RiserSensorFaultsHard-v1: [0, 1, 2]
      RiserHeaveHard-v1: [0, 1, 2]
    status: current
    train: bash results/suite_train.sh apg {env} {seed}
    curves: apg
  suite_apg_w200:
    label: APG from scratch as suite_apg with 200-period windows (20 s; 79 updates), 1M env steps
    method: APG from scratch
    envs: {RiserActuatorHard-v1: [0, 1, 2], RiserHeaveHard-v1: [0]}
    status: ablation
    train: bash results/suite_train.sh apg_w200 {env} {seed}
    curves: apg
  suite_ppo_residual_lqg_actuator:
    label: residual PPO on the actuator-aware LQG (the random task's residual recipe), 1M env steps
    method: residual PPO
    envs: {RiserActuatorHard-v1: [0, 1, 2]}
    status: current
    train: bash results/suite_train.sh ppo_residual_lqg_actuator {env} {seed}
    curves: validation
  suite_ppo_residual_lqg_faults:
    label: residual PPO on the sensor-fault-aware LQG (the random task's residual recipe), 1M env steps
    method: residual PPO
    envs: {RiserSensorFaultsHard-v1: [0, 1, 2]}
    status: current
    train: bash results/suite_train.sh ppo_residual_lqg_faults {env} {seed}
    curves: validation
  suite_ppo_residual_lqg:
    label: residual PPO on LQG (the random task's residual recipe), 1M env steps
    method: residual PPO
    envs: {RiserVIVHard-v1: [0, 1, 2], RiserHeaveHard-v1: [0, 1, 2]}
    status: current
    train: bash results/suite_train.sh ppo_residual_lqg {env} {seed}
    curves: validation
