# The results manifest: every experiment family whose models are committed under results/models/,
# and how each was trained. results/reproduce.py reads it to evaluate the models,
# results/aggregate.py to name and order the rows of benchmark.md, legacy.md and the README's
# headline, results/learning_curves.py to draw the curves, and results/train.py
# (`bash results/train.sh <family> <env> <seed> ...`) to train a family. The tables read a row's
# budget, algorithm and recipe from the models' own config.json (apg.json), what each run recorded,
# never from the training commands here.
#
# Each entry (its key is the model-directory stem: a model lives in models/<env>_<id>_s<seed>/):
#   label:   what the row is, for a reader of the tables
#   method:  the headline groups rows by method; each method's current row is its headline row
#   envs:    the task id each model family was trained on -> its training seeds
#   status:  current (the method's recipe), ablation (kept for comparison) or legacy (-v0 era);
#            one status for all envs, or one per env
#   train:   how a seed was trained, or one per env: {trainer: <a key of trainers:>, run: <the run
#            directory's stem, default the entry's key>, and the trainer's fields}; or
#            {history: <the command that trained it, recorded>} where no trainer reproduces it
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

# The trainers: one program and the arguments its families share. `bash results/train.sh <family>
# <env> <seed> ...` fills a family's trainer with the family's train: fields and, per seed, runs
# it in <runs>/<env>_<run>_s<seed>/ (a run directory that exists is resumed: train.py --resume; a
# finished agents.apg run, which has no checkpoints, is kept, an unfinished one restarts), then
# copies the model into models/<env>_<family>_s<seed>/. --dry-run prints the commands.
#   program:  train.py or agents.apg (results/manifest.py, PROGRAMS: the files a model is made of)
#   runs:     the folder its run directories land in
#   args:     the program's arguments: {env}, {seed}, {run} (the run directory) and the trainer's
#             fields in braces, each filled from the family's train: or else from defaults:
#   defaults: the fields a family may leave out
trainers:
  scratch_ppo:  # PPO from scratch, 1 s decisions (action repeat 10), 2M env steps (studies/ppo_divergence.md)
    program: train.py
    runs: runs/scratch_ppo
    args: >-
      --algo ppo --no-residual --env {env} --recipe --timesteps {timesteps} --eval-freq 25000 --eval-episodes 4
      --checkpoint-freq 50000 --seed {seed} --action-repeat 10 --hp gamma=0.99 {ramp} --action-scale 1 --history 1
      --out {run} --no-progress
    defaults: {timesteps: 200000, ramp: ""}
  scratch_offpolicy:  # SAC or TD3 from scratch, the recipe's budget (studies/offpolicy_scratch.md)
    program: train.py
    runs: runs/scratch_offpolicy
    args: >-
      --algo {algo} --no-residual --env {env} --recipe --eval-freq 5000 --eval-episodes 4 --checkpoint-freq 10000
      --seed {seed} --out {run} --no-progress
  scratch_ppo_lstm:  # recurrent PPO from scratch, PPO's recipe (studies/ppo_search.md)
    program: train.py
    runs: runs/ppo_lstm
    args: >-
      --algo ppo_lstm --no-residual --env {env} --recipe --eval-freq 25000 --eval-episodes 4 --checkpoint-freq 25000
      --seed {seed} --out {run} --no-progress
  residual_ppo:  # residual PPO on a base law, the recipe's 2M env steps (studies/residual_ppo.md)
    program: train.py
    runs: runs/residual_ppo
    args: >-
      --algo ppo --residual --base {base} --env {env} --recipe --eval-freq 100000 --eval-episodes 4
      --checkpoint-freq 100000 --seed {seed} {options} --out {run} --no-progress
    defaults: {base: adaptive, options: ""}
  residual_offpolicy:  # residual SAC or TD3 on a base law, 300k env steps (studies/residual_offpolicy.md)
    program: train.py
    runs: runs/residual_offpolicy
    args: >-
      --algo {algo} --residual --base {base} --env {env} --recipe --eval-freq 20000 --eval-episodes 4
      --checkpoint-freq 20000 --seed {seed} --out {run} --no-progress
    defaults: {base: adaptive}
  apg:  # a policy trained through the differentiable model, 16 episodes x 50-period windows (studies/apg.md)
    program: agents.apg
    runs: runs/apg
    args: --env {env} --seed {seed} --iterations {iterations} {options} --out {run}
    defaults: {options: ""}
  # The task suite's: trained on a suite task's training split, selected on its validation seeds;
  # a budget of n env steps is --timesteps n/10 for 1 s decisions, n for residual PPO (0.1 s), and
  # n / (64 x window) updates for APG.
  suite_scratch_ppo:  # PPO from scratch, 1 s decisions ramped in, 1M env steps
    program: train.py
    runs: runs/suite
    args: >-
      --algo {algo} --no-residual --env {env} --recipe --timesteps {timesteps} --action-ramp {options}
      --eval-freq 25000 --eval-episodes 4 --checkpoint-freq 25000 --seed {seed} --out {run} --no-progress
    defaults: {algo: ppo, timesteps: 100000, options: ""}
  suite_scratch_sac:  # SAC (SB3's, or SBX's SAC, TQC or CrossQ) from scratch, 1 s decisions, force bounded to 15 % of the limits, 1M env steps
    program: train.py
    runs: runs/suite
    args: >-
      --algo {algo} --no-residual --env {env} --recipe --timesteps {timesteps} {options} --eval-freq 5000
      --eval-episodes 4 --checkpoint-freq 10000 --seed {seed} --out {run} --no-progress
    defaults: {algo: sac, timesteps: 100000, options: ""}
  suite_residual_ppo:  # residual PPO on a baseline of baselines/registry.py, 1M env steps
    program: train.py
    runs: runs/suite
    args: >-
      --algo ppo --residual --base {base} --env {env} --recipe --timesteps {timesteps} --eval-freq 100000
      --eval-episodes 4 --checkpoint-freq 100000 --seed {seed} --out {run} --no-progress
    defaults: {timesteps: 1000000}
  suite_apg:  # APG from scratch, 64 episodes x 50-period windows, 1M env steps (313 updates)
    program: agents.apg
    runs: runs/suite
    args: --env {env} --seed {seed} --batch 64 --window {window} --iterations {iterations} --out {run}
    defaults: {window: 50, iterations: 313}

experiments:
  ppo_scratch:
    label: PPO from scratch, the recipe (1 s decisions ramped in)
    method: PPO from scratch
    envs: {RiserVessel3D-v1: [0, 1, 2, 3, 4], RiserVessel3DRandom-v1: [0, 1, 2, 3, 4]}
    status: current
    train: {trainer: scratch_ppo, ramp: --action-ramp, run: ppo_scratch_ramp}
    curves: validation
    study: studies/decision_interval.md
  ppo_scratch_hold:
    label: PPO from scratch, the recipe with held decisions (before the ramp)
    method: PPO from scratch
    envs: {RiserVessel3D-v1: [0, 1, 2, 3, 4], RiserVessel3DRandom-v1: [0, 1, 2, 3, 4]}
    status: ablation
    train: {trainer: scratch_ppo, ramp: --no-action-ramp, run: ppo_scratch_hold}
    curves: validation
    study: studies/ppo_divergence.md
  sac_scratch:
    label: SAC from scratch, the recipe (force bounded to 15 % of the limits)
    method: SAC from scratch
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: current
    train: {trainer: scratch_offpolicy, algo: sac}
    curves: validation
    study: studies/offpolicy_scratch.md
  sac_scratch_unbounded:
    label: SAC from scratch, the recipe before the force bound
    method: SAC from scratch
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0]}
    status: ablation
    train: {history: "git checkout a0a8f3f && STEPS=30000 bash results/scratch_offpolicy.sh sac {env} {seed}"}
    curves: validation
    study: studies/offpolicy_scratch.md
  td3_scratch:
    label: TD3 from scratch, SAC's fixes and the force bound
    method: TD3 from scratch
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: current
    train: {trainer: scratch_offpolicy, algo: td3}
    curves: validation
    study: studies/offpolicy_scratch.md
  ppo_lstm_scratch:
    label: recurrent PPO (LSTM) from scratch, PPO's recipe
    method: recurrent PPO from scratch
    envs: {RiserVessel3DRandom-v1: [0, 1]}
    status: current
    train: {trainer: scratch_ppo_lstm}
    curves: validation
    study: studies/ppo_search.md
  ppo_residual_horizon_2M:
    label: residual PPO on the adaptive law, the nominal recipe (gamma 0.999, GAE lambda 0.99)
    method: residual PPO
    envs: {RiserVessel3D-v1: [0, 1, 2, 3, 4]}
    status: current
    train: {trainer: residual_ppo, run: ppo_residual_adaptive}
    curves: validation
    study: studies/residual_ppo.md
  ppo_residual_recipe_2M:
    label: residual PPO on the adaptive law, gamma 0.99 (the random task's recipe)
    method: residual PPO
    envs: {RiserVessel3D-v1: [0, 1, 2, 3, 4], RiserVessel3DRandom-v1: [0, 1, 2, 3, 4]}
    status: {RiserVessel3D-v1: ablation, RiserVessel3DRandom-v1: current}
    train:
      RiserVessel3D-v1:
        {trainer: residual_ppo, options: --hp gamma=0.99 gae_lambda=0.95, run: ppo_residual_adaptive_gamma0.99_gae_lambda0.95}
      RiserVessel3DRandom-v1: {trainer: residual_ppo, run: ppo_residual_adaptive}
    curves: validation
    study: studies/residual_ppo.md
  ppo_residual_recipe_1M:
    label: residual PPO on the adaptive law, gamma 0.99, half the budget
    method: residual PPO
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: ablation
    train:
      trainer: residual_ppo
      options: --timesteps 1000000 --hp gamma=0.99 gae_lambda=0.95
      run: ppo_residual_adaptive_steps1000000_gamma0.99_gae_lambda0.95
    curves: validation
    study: studies/residual_ppo.md
  ppo_residual_recipe_2M_on_pd:
    label: residual PPO on the tuned PD, gamma 0.99
    method: residual PPO
    envs: {RiserVessel3D-v1: [0, 1, 2, 3, 4], RiserVessel3DRandom-v1: [0, 1, 2, 3, 4]}
    status: ablation
    train: {trainer: residual_ppo, base: pd, options: --hp gamma=0.99 gae_lambda=0.95, run: ppo_residual_pd_gamma0.99_gae_lambda0.95}
    curves: validation
    study: studies/residual_ppo.md
  sac_residual_recipe:
    label: residual SAC on the adaptive law, the recipe (alpha 0.1)
    method: residual SAC
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: current
    train: {trainer: residual_offpolicy, algo: sac, run: sac_residual_adaptive}
    curves: validation
    study: studies/residual_offpolicy.md
  sac_residual_recipe_on_pd:
    label: residual SAC on the tuned PD, the recipe (alpha 0.1)
    method: residual SAC
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: ablation
    train: {trainer: residual_offpolicy, algo: sac, base: pd, run: sac_residual_pd}
    curves: validation
    study: studies/residual_offpolicy.md
  td3_residual_recipe:
    label: residual TD3 on the adaptive law, the recipe (alpha 0.1, policy delay 8)
    method: residual TD3
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: current
    train: {trainer: residual_offpolicy, algo: td3, run: td3_residual_adaptive}
    curves: validation
    study: studies/residual_offpolicy.md
  td3_residual_recipe_on_pd:
    label: residual TD3 on the tuned PD, the recipe (alpha 0.1, policy delay 8)
    method: residual TD3
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: ablation
    train: {trainer: residual_offpolicy, algo: td3, base: pd, run: td3_residual_pd}
    curves: validation
    study: studies/residual_offpolicy.md
  apg:
    label: "APG: an MLP trained through the differentiable model"
    method: APG from scratch
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: ablation
    train: {trainer: apg, iterations: 400}
    curves: apg
    study: studies/apg.md
  apg_residual_rate50:
    label: APG residual on the adaptive law (alpha 0.5), rate cost x50 in training (the nominal setting)
    method: residual APG
    envs: {RiserVessel3D-v1: [0, 1, 2]}
    status: current
    train: {trainer: apg, iterations: 400, options: --residual-alpha 0.5 --rate-penalty 50}
    curves: apg
    study: studies/apg.md
  apg_residual:
    label: APG residual on the adaptive law (alpha 0.5), the task's cost (the random task's setting)
    method: residual APG
    envs: {RiserVessel3D-v1: [0, 1, 2], RiserVessel3DRandom-v1: [0, 1, 2]}
    status: {RiserVessel3D-v1: ablation, RiserVessel3DRandom-v1: current}
    train: {trainer: apg, iterations: 400, options: --residual-alpha 0.5}
    curves: apg
    study: studies/apg.md
  apg_residual_on_pd:
    label: APG residual on the tuned PD (through the law), 5 s windows
    method: residual APG
    envs: {RiserVessel3DRandom-v1: [0]}
    status: ablation
    train: {trainer: apg, iterations: 400, options: --residual-alpha 0.5 --base pd}
    study: studies/apg.md
  apg_residual_on_pd_w200:
    label: APG residual on the tuned PD (through the law), 20 s windows
    method: residual APG
    envs: {RiserVessel3DRandom-v1: [0, 1, 2]}
    status: ablation
    train: {trainer: apg, iterations: 150, options: --window 200 --residual-alpha 0.5 --base pd}
    curves: apg
    study: studies/apg.md
  apg_residual_on_pd_w500:
    label: APG residual on the tuned PD (through the law), 50 s windows
    method: residual APG
    envs: {RiserVessel3DRandom-v1: [0]}
    status: ablation
    train: {trainer: apg, iterations: 80, options: --window 500 --residual-alpha 0.5 --base pd}
    study: studies/apg.md
  apg_residual_on_lqg:
    label: APG residual on LQG (the law held constant), 5 s windows
    method: residual APG
    envs: {RiserVessel3DRandom-v1: [0]}
    status: ablation
    train: {trainer: apg, iterations: 400, options: --residual-alpha 0.5 --base lqg}
    study: studies/apg.md
  # The -v0 era (issue 10's first sweeps; a crash was not yet charged the limit's cost): 50-150k
  # env steps, trained by `python sweep.py sweeps/<file>.yaml` on the -v0 tasks, then copied into
  # models/ by results/collect.sh (removed since: `git show 49ef919:results/collect.sh`).
  ppo_plain:
    label: PPO from scratch, library defaults
    method: PPO from scratch
    envs: {RiserVessel3D-v0: [0, 1, 2], RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: {history: python sweep.py sweeps/results.yaml}
  sac_plain:
    label: SAC from scratch, library defaults
    method: SAC from scratch
    envs: {RiserVessel3D-v0: [0, 1, 2], RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: {history: python sweep.py sweeps/results.yaml}
  sac_residual:
    label: residual SAC on the adaptive law (alpha 0.2)
    method: residual SAC
    envs: {RiserVessel3D-v0: [0, 1, 2], RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: {history: python sweep.py sweeps/results.yaml}
  ppo_residual:
    label: residual PPO on the adaptive law (alpha 0.5)
    method: residual PPO
    envs: {RiserVessel3D-v0: [0, 1, 2], RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: {history: python sweep.py sweeps/results.yaml}
  ppo_residual_150k:
    label: residual PPO on the adaptive law, 3x the budget
    method: residual PPO
    envs: {RiserVessel3D-v0: [0, 1, 2]}
    status: legacy
    train: {history: python sweep.py sweeps/results_long.yaml}
  ppo_residual_lr3e-5_150k:
    label: residual PPO on the adaptive law, lr 3e-5, 3x the budget
    method: residual PPO
    envs: {RiserVessel3D-v0: [0, 1, 2]}
    status: legacy
    train: {history: python sweep.py sweeps/results_long_lr3e-5.yaml}
  ppo_residual_smooth_150k:
    label: residual PPO on the adaptive law, smoothing 0.9, 3x the budget
    method: residual PPO
    envs: {RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: {history: python sweep.py sweeps/results_random_smooth.yaml}
  ppo_residual_on_pd:
    label: residual PPO on the tuned PD
    method: residual PPO
    envs: {RiserVessel3D-v0: [0, 1, 2], RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: {history: python sweep.py sweeps/results_pd_base.yaml}
  ppo_residual_smooth_on_pd:
    label: residual PPO on the tuned PD, smoothing 0.9
    method: residual PPO
    envs: {RiserVessel3D-v0: [0, 1, 2], RiserVessel3DRandom-v0: [0, 1, 2]}
    status: legacy
    train: {history: python sweep.py sweeps/results_pd_base.yaml}

# The task suite's trained families (riser_gym.suite(); results/suite.py scores them on each task's
# test split, results/suite.md). Each is trained on the task's training split by a suite_ trainer,
# selected on validation seeds of that split.
suite:
  suite_ppo_scratch:
    label: PPO from scratch (the random task's recipe, 1 s decisions ramped in), 1M env steps
    method: PPO from scratch
    envs:
      RiserVIVHard-v1: [0, 1, 2]
      RiserActuatorHard-v1: [0, 1, 2]
      RiserSensorFaultsHard-v1: [0, 1, 2]
      RiserHeaveHard-v1: [0, 1, 2]
      RiserOffshoreHard-v2: [0, 1, 2]
      RiserVIVHard-v2: [0, 1, 2]
      RiserHeaveHard-v2: [0, 1, 2]
    status: current
    train: {trainer: suite_scratch_ppo}
    curves: validation
  suite_ppo_scratch_2m:
    label: PPO from scratch as suite_ppo_scratch, 2M env steps (the recipe's budget on the base tasks)
    method: PPO from scratch
    envs: {RiserHeaveHard-v1: [0, 1, 2], RiserVIVHard-v2: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_ppo, timesteps: 200000}
    curves: validation
  suite_ppo_scratch_4m:
    label: PPO from scratch as suite_ppo_scratch, 4M env steps
    method: PPO from scratch
    envs:
      RiserVIVHard-v1: [0, 1, 2]
      RiserActuatorHard-v1: [0, 1, 2]
      RiserSensorFaultsHard-v1: [0, 1, 2]
      RiserHeaveHard-v1: [0, 1, 2]
      RiserHeaveHard-v2: [0, 1, 2]
    status: ablation
    train: {trainer: suite_scratch_ppo, timesteps: 400000}
    curves: validation
  suite_ppo_scratch_history_4m:
    label: PPO from scratch as suite_ppo_scratch_4m observing its previous decision and a stack of its last 4 observations, 4M env steps
    method: PPO from scratch
    envs: {RiserActuatorHard-v1: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_ppo, timesteps: 400000, options: --previous-action --history 4}
    curves: validation
  suite_ppo_scratch_8m:
    label: PPO from scratch as suite_ppo_scratch, 8M env steps
    method: PPO from scratch
    envs:
      RiserHeaveHard-v1: [0, 1, 2]
      RiserActuatorHard-v1: [0, 1, 2]
      RiserVIVHard-v1: [0, 1, 2]
      RiserSensorFaultsHard-v1: [0, 1, 2]
      RiserHeaveHard-v2: [0, 1, 2]
    status: ablation
    train: {trainer: suite_scratch_ppo, timesteps: 800000}
    curves: validation
  suite_ppo_scratch_16m:
    label: PPO from scratch as suite_ppo_scratch, 16M env steps
    method: PPO from scratch
    envs: {RiserSensorFaultsHard-v1: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_ppo, timesteps: 1600000}
    curves: validation
  suite_ppo_scratch_privileged:
    label: PPO from scratch as suite_ppo_scratch with a privileged critic (it sees the simulator's true state in training; the actor the sensors), 1M env steps
    method: PPO from scratch, privileged critic
    envs: {RiserActuatorHard-v1: [0, 1, 2], RiserSensorFaultsHard-v1: [0, 1, 2], RiserOffshoreHard-v2: [0, 1, 2]}
    status: current
    train: {trainer: suite_scratch_ppo, options: --privileged-critic}
    curves: validation
  suite_ppo_scratch_privileged_4m:
    label: PPO from scratch with a privileged critic as suite_ppo_scratch_privileged, 4M env steps
    method: PPO from scratch, privileged critic
    envs: {RiserSensorFaultsHard-v1: [0, 1, 2], RiserOffshoreHard-v2: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_ppo, timesteps: 400000, options: --privileged-critic}
    curves: validation
  suite_ppo_scratch_privileged_8m:
    label: PPO from scratch with a privileged critic as suite_ppo_scratch_privileged, 8M env steps
    method: PPO from scratch, privileged critic
    envs: {RiserOffshoreHard-v2: [0, 1, 2], RiserSensorFaultsHard-v1: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_ppo, timesteps: 800000, options: --privileged-critic}
    curves: validation
  suite_ppo_scratch_privileged_16m:
    label: PPO from scratch with a privileged critic as suite_ppo_scratch_privileged, 16M env steps
    method: PPO from scratch, privileged critic
    envs: {RiserOffshoreHard-v2: [0, 1, 2], RiserSensorFaultsHard-v1: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_ppo, timesteps: 1600000, options: --privileged-critic}
    curves: validation
  suite_ppo_scratch_privileged_32m:
    label: PPO from scratch with a privileged critic as suite_ppo_scratch_privileged, 32M env steps
    method: PPO from scratch, privileged critic
    envs: {RiserOffshoreHard-v2: [0, 1, 2], RiserSensorFaultsHard-v1: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_ppo, timesteps: 3200000, options: --privileged-critic}
    curves: validation
  suite_ppo_lstm_scratch:
    label: recurrent PPO (sb3-contrib's RecurrentPPO, an LSTM of 64 before actor and critic) from scratch as suite_ppo_scratch, 1M env steps
    method: recurrent PPO from scratch
    envs: {RiserActuatorHard-v1: [0, 1, 2], RiserSensorFaultsHard-v1: [0, 1, 2], RiserOffshoreHard-v2: [0, 1, 2]}
    status: current
    train: {trainer: suite_scratch_ppo, algo: ppo_lstm}
    curves: validation
  suite_ppo_lstm_scratch_2m:
    label: recurrent PPO from scratch as suite_ppo_lstm_scratch, 2M env steps
    method: recurrent PPO from scratch
    envs: {RiserSensorFaultsHard-v1: [0, 1, 2], RiserOffshoreHard-v2: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_ppo, algo: ppo_lstm, timesteps: 200000}
    curves: validation
  suite_ppo_lstm_scratch_4m:
    label: recurrent PPO from scratch as suite_ppo_lstm_scratch, 4M env steps
    method: recurrent PPO from scratch
    envs: {RiserOffshoreHard-v2: [0, 1, 2], RiserSensorFaultsHard-v1: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_ppo, algo: ppo_lstm, timesteps: 400000}
    curves: validation
  suite_ppo_lstm_scratch_8m:
    label: recurrent PPO from scratch as suite_ppo_lstm_scratch, 8M env steps
    method: recurrent PPO from scratch
    envs: {RiserSensorFaultsHard-v1: [0, 1, 2], RiserOffshoreHard-v2: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_ppo, algo: ppo_lstm, timesteps: 800000}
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
    train: {trainer: suite_scratch_sac}
    curves: validation
  suite_sbx_sac_scratch:
    label: SBX SAC (JAX) from scratch (the random task's searched recipe, sweeps/sbx_search.yaml; 1 s decisions, force bounded to 15 % of the limits), 1M env steps
    method: SBX SAC from scratch
    envs: &sbx_suite_tasks  # suite v2's hard tasks (actuator and faults v2 are v1's), 3 seeds
      RiserVIVHard-v2: [0, 1, 2]
      RiserActuatorHard-v1: [0, 1, 2]
      RiserSensorFaultsHard-v1: [0, 1, 2]
      RiserHeaveHard-v2: [0, 1, 2]
      RiserOffshoreHard-v2: [0, 1, 2]
    status: current
    train: {trainer: suite_scratch_sac, algo: sbx_sac}
    curves: validation
  suite_sbx_crossq_scratch:
    label: SBX CrossQ (JAX) from scratch (the random task's searched recipe, sweeps/sbx_search.yaml; 1 s decisions, force bounded to 15 % of the limits), 1M env steps
    method: SBX CrossQ from scratch
    envs: *sbx_suite_tasks
    status: current
    train: {trainer: suite_scratch_sac, algo: sbx_crossq}
    curves: validation
  suite_sbx_crossq_scratch_2m:
    label: SBX CrossQ (JAX) from scratch as suite_sbx_crossq_scratch, 2M env steps
    method: SBX CrossQ from scratch
    envs: {RiserActuatorHard-v1: [0, 1, 2], RiserHeaveHard-v2: [0, 1, 2], RiserVIVHard-v2: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_sac, algo: sbx_crossq, timesteps: 200000}
    curves: validation
  suite_sbx_crossq_scratch_4m:
    label: SBX CrossQ (JAX) from scratch as suite_sbx_crossq_scratch, 4M env steps
    method: SBX CrossQ from scratch
    envs: {RiserActuatorHard-v1: [0, 1, 2], RiserHeaveHard-v2: [0, 1, 2], RiserVIVHard-v2: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_sac, algo: sbx_crossq, timesteps: 400000}
    curves: validation
  suite_sbx_crossq_scratch_8m:
    label: SBX CrossQ (JAX) from scratch as suite_sbx_crossq_scratch, 8M env steps
    method: SBX CrossQ from scratch
    envs: {RiserActuatorHard-v1: [0, 1, 2], RiserHeaveHard-v2: [0, 1, 2], RiserVIVHard-v2: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_sac, algo: sbx_crossq, timesteps: 800000}
    curves: validation
  suite_sbx_crossq_scratch_tuned:
    label: SBX CrossQ (JAX) from scratch with actuator hard's searched step sizes and discount (sweeps/sbx_crossq_hard.yaml's best sample there), 1M env steps
    method: SBX CrossQ from scratch, tuned on the task
    envs: {RiserActuatorHard-v1: [0, 1, 2]}
    status: ablation
    train:
      trainer: suite_scratch_sac
      algo: sbx_crossq
      options: --hp learning_rate=1.6925e-4 qf_learning_rate=1.3275e-3 gamma=0.98
    curves: validation
  suite_sbx_tqc_scratch:
    label: SBX TQC (JAX) from scratch (the random task's searched recipe, sweeps/sbx_search.yaml and sbx_tqc_quantiles.yaml; 1 s decisions, force bounded to 15 % of the limits), 1M env steps
    method: SBX TQC from scratch
    envs: *sbx_suite_tasks
    status: current
    train: {trainer: suite_scratch_sac, algo: sbx_tqc}
    curves: validation
  suite_sbx_tqc_scratch_2m:
    label: SBX TQC (JAX) from scratch as suite_sbx_tqc_scratch, 2M env steps
    method: SBX TQC from scratch
    envs: {RiserHeaveHard-v2: [0, 1, 2], RiserActuatorHard-v1: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_sac, algo: sbx_tqc, timesteps: 200000}
    curves: validation
  suite_sbx_tqc_scratch_4m:
    label: SBX TQC (JAX) from scratch as suite_sbx_tqc_scratch, 4M env steps
    method: SBX TQC from scratch
    envs: {RiserHeaveHard-v2: [0, 1, 2], RiserActuatorHard-v1: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_sac, algo: sbx_tqc, timesteps: 400000}
    curves: validation
  suite_sbx_tqc_scratch_8m:
    label: SBX TQC (JAX) from scratch as suite_sbx_tqc_scratch, 8M env steps
    method: SBX TQC from scratch
    envs: {RiserHeaveHard-v2: [0, 1, 2], RiserActuatorHard-v1: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_sac, algo: sbx_tqc, timesteps: 800000}
    curves: validation
  suite_sbx_tqc_scratch_16m:
    label: SBX TQC (JAX) from scratch as suite_sbx_tqc_scratch, 16M env steps
    method: SBX TQC from scratch
    envs: {RiserHeaveHard-v2: [0, 1, 2]}
    status: ablation
    train: {trainer: suite_scratch_sac, algo: sbx_tqc, timesteps: 1600000}
    curves: validation
  suite_sac_scratch_nosde:
    label: SAC from scratch as suite_sac_scratch with Gaussian exploration instead of gSDE (use_sde False), 1M env steps
    method: SAC from scratch
    envs: {RiserSensorFaultsHard-v1: [0]}
    status: ablation
    train: {trainer: suite_scratch_sac, options: --hp use_sde=False}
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
    train: {trainer: suite_apg}
    curves: apg
  suite_apg_w200:
    label: APG from scratch as suite_apg with 200-period windows (20 s; 79 updates), 1M env steps
    method: APG from scratch
    envs: {RiserActuatorHard-v1: [0, 1, 2], RiserHeaveHard-v1: [0]}
    status: ablation
    train: {trainer: suite_apg, window: 200, iterations: 79}
    curves: apg
  suite_ppo_residual_lqg_actuator:
    label: residual PPO on the actuator-aware LQG (the random task's residual recipe, with the safe start of docs/training.md), 1M env steps
    method: residual PPO
    envs: {RiserActuatorHard-v1: [0, 1, 2]}
    status: current
    train: {trainer: suite_residual_ppo, base: lqg_actuator}
    curves: validation
  suite_ppo_residual_lqg_faults:
    label: residual PPO on the sensor-fault-aware LQG (the random task's residual recipe, with the safe start of docs/training.md), 1M env steps
    method: residual PPO
    envs: {RiserSensorFaultsHard-v1: [0, 1, 2]}
    status: current
    train: {trainer: suite_residual_ppo, base: lqg_faults}
    curves: validation
  suite_ppo_residual_lqg:
    label: residual PPO on LQG (the random task's residual recipe, with the safe start of docs/training.md), 1M env steps
    method: residual PPO
    envs: {RiserVIVHard-v1: [0, 1, 2], RiserHeaveHard-v1: [0, 1, 2]}
    status: current
    train: {trainer: suite_residual_ppo, base: lqg}
    curves: validation
