"""Sweeps of ``train.py`` + ``evaluate.py`` runs on Ray: grids of trials and a Ray Tune search.

A sweep file (YAML) declares a grid, the fixed ``train.py`` settings and the ``evaluate.py``
settings::

    name: results
    out: runs/sweeps/results          # <sweep_out>; ``sweep.py --out`` overrides it
    grid: {env: [RiserVessel3D-v1], algo: [ppo, sac], residual: [false, true], seed: [0, 1, 2]}
    train: {timesteps: 50000, n_envs: 8, hp: {sac: {batch_size: 256}}}
    evaluate: {policies: [zero, pd, sgn, adaptive], episodes: 20, seed: 20000}
    ray: {cpus_per_trial: 1, max_retries: 3}

Each point of the grid is a *trial* with a deterministic name (:func:`trial_name`) and the
directory ``<sweep_out>/<trial_name>/``: ``train.py --out <trial>`` (``train.log``), then
``evaluate.py`` with the trial's agent and the baselines on held-out seeds into ``<trial>/eval/``
(``eval.log``). Keys of ``grid``/``train`` are ``train.py`` flags in snake case (``algo, env,
residual, alpha, history, timesteps, seed, n_envs, eval_freq, eval_episodes, eval_seed,
checkpoint_freq, env_kwargs``) or ``hp.<field>`` of :mod:`agents.config`; ``train.hp`` maps an
algorithm to its fixed hyperparameters.

Fault tolerance lives in the files, not in the scheduler's memory, so it survives anything:

* a trial whose ``eval/summary.json`` exists is done and never rerun (evaluate writes into
  ``eval.partial/`` and renames it when complete);
* a trial with a ``config.json`` resumes through ``train.py --resume`` from its latest intact
  checkpoint (a checkpoint cut short by a kill is set aside); one that finished training
  (``summary.json`` + ``final_model.zip``) goes straight to evaluation;
* Ray retries a failed or killed trial (``max_retries``, exceptions included), and rerunning
  an interrupted sweep's command picks up every trial where its files stop.

Trials run as Ray tasks (``num_cpus=cpus_per_trial``; one per core by default), each starting
its ``train.py``/``evaluate.py`` as a child process with that many threads and tied to the
task's life (Linux ``PR_SET_PDEATHSIG``), so a killed worker leaves no orphan writing into
the trial. The package imports Ray (and PyYAML) only inside the functions that need them; nothing else
in the project imports it. Modules: :mod:`~agents.sweep.spec` (the file), :mod:`~agents.sweep.trials`
(the grid's trials), :mod:`~agents.sweep.runner` (running them), :mod:`~agents.sweep.summary`
(their files and tables), :mod:`~agents.sweep.tune` (the search).
"""

from __future__ import annotations

from agents.sweep.runner import TrialError, child_main, init_ray, run_sweep, run_trial
from agents.sweep.spec import SpecError, check_spec, load_spec
from agents.sweep.summary import is_done, trial_row, write_summary
from agents.sweep.trials import evaluate_argv, expand_trials, make_trial, train_argv, trial_name
from agents.sweep.tune import run_search

__all__ = [
    "SpecError",
    "TrialError",
    "check_spec",
    "child_main",
    "evaluate_argv",
    "expand_trials",
    "init_ray",
    "is_done",
    "load_spec",
    "make_trial",
    "run_search",
    "run_sweep",
    "run_trial",
    "train_argv",
    "trial_name",
    "trial_row",
    "write_summary",
]
