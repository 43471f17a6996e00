"""SBX's SAC, TQC and CrossQ (JAX, the ``[jax]`` extra) wherever an SB3 algorithm goes: a train.py
run from the recipe, resumed from a checkpoint to the uninterrupted run's very parameters,
scored by evaluate.py's loader as the run's own evaluation scored it; a zero-initialised head;
a sweep whose trial is killed after its first checkpoint and retried; and the one-line message
when the extra is missing.

CI installs the extra, so these tests import jax and sbx at the top: without the extra they fail
(an import error at collection), they do not skip."""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import jax
import numpy as np
import pytest
import sbx  # the extra is installed: CI fails here without it

from agents.callbacks import seeded
from agents.checkpoints import find_checkpoints
from agents.cli import evaluate, train
from agents.config import SBX_ALGORITHMS
from agents.factory import load_model

ENV = "RiserVessel3DRandom-v1"
SHORT = {"max_episode_steps": 50}  # 5 decisions of 1 s: episodes end and restart while training
#: Tiny networks and batches: the run is about the machinery, not learning (each algorithm's
#: recipe gives everything else: 1 s decisions, the force bound, the previous action, zero init).
HP = {
    "sbx_sac": {"learning_starts": 32, "batch_size": 32, "buffer_size": 1000, "net_arch": [16, 16]},
    "sbx_tqc": {"learning_starts": 32, "batch_size": 32, "buffer_size": 1000, "net_arch": [16, 16], "n_quantiles": 5},
    "sbx_crossq": {
        "learning_starts": 32,
        "batch_size": 32,
        "buffer_size": 1000,
        "net_arch": [16, 16],
        "critic_net_arch": [32, 32],
    },
}
#: train.py's flags of the tiny run (the sweep's trials take the same settings, so that their
#: processes find the in-process run's compiled programs in JAX's cache).
RUN = {
    "no_residual": None,
    "env": ENV,
    "timesteps": 128,
    "n_envs": 2,
    "eval_freq": 64,
    "eval_episodes": 2,
    "checkpoint_freq": 32,
}


def _hp_flags(algo: str) -> list[str]:
    return [
        f"{key}={','.join(map(str, value)) if isinstance(value, list) else value}" for key, value in HP[algo].items()
    ]


def _train(out: Path, algo: str) -> Path:
    flags = [f"--{key.replace('_', '-')}" + ("" if value is None else f"={value}") for key, value in RUN.items()]
    train.main(
        ["--algo", algo, *flags, "--out", str(out), "--env-kwargs", json.dumps(SHORT), "--no-progress"]
        + ["--hp", *_hp_flags(algo)]
    )
    return out


def _learnt(model) -> list[np.ndarray]:
    """Every array an SBX model learns: its networks' train states (parameters, optimiser moments,
    batch statistics) and the entropy coefficient's."""
    states = [value for name, value in sorted(vars(model.policy).items()) if name.endswith("_state")]
    return [np.asarray(leaf) for leaf in jax.tree.leaves([*states, model.ent_coef_state])]


@pytest.mark.parametrize("algo", SBX_ALGORITHMS)
def test_a_run_resumed_from_its_checkpoint_ends_as_the_uninterrupted_one_and_evaluates(tmp_path, algo):
    out = _train(tmp_path / "uninterrupted", algo)
    config = json.loads((out / "config.json").read_text())
    assert config["algo"] == algo and config["recipe"] == f"agents/hyperparams/{algo}.yml#{ENV}"
    assert config["zero_init"] and config["action_repeat"] == 10  # the recipe's
    assert config["versions"]["sbx"] == sbx.__version__ and config["versions"]["jax"] == jax.__version__
    assert [c.steps for c in find_checkpoints(out / "checkpoints")] == [96, 64]
    uninterrupted = load_model(algo, out / "final_model.zip")
    assert uninterrupted.num_timesteps == 128

    # a kill after the checkpoint of step 64: the newer one, the final model and the summary never written
    killed = tmp_path / "killed"
    shutil.copytree(out, killed)
    shutil.rmtree(killed / "checkpoints" / "step_000000000096")
    for name in ("final_model.zip", "summary.json", "vecnormalize.pkl"):
        (killed / name).unlink()
    train.main(["--resume", str(killed), "--no-progress"])
    resumed = load_model(algo, killed / "final_model.zip")
    assert resumed.num_timesteps == 128
    learnt, expected = _learnt(resumed), _learnt(uninterrupted)
    assert len(learnt) == len(expected) > 6
    assert all(np.array_equal(a, b) for a, b in zip(learnt, expected, strict=True))  # to the bit
    evaluations = json.loads((out / "evaluations.json").read_text())
    assert seeded(json.loads((killed / "evaluations.json").read_text())) == seeded(evaluations)

    # evaluate.py loads the run's model and its stack, and scores it as the run's last evaluation did
    evaluate.main(
        ["--policies", str(out / "final_model.zip"), "--episodes", "2", "--seed", str(config["eval_seed"])]
        + ["--env", ENV, "--env-kwargs", json.dumps(SHORT), "--no-plots", "--out", str(tmp_path / "eval")]
    )
    summary = json.loads((tmp_path / "eval" / "summary.json").read_text())["policies"]
    assert evaluations[-1]["timesteps"] == 128
    assert summary["uninterrupted/final_model"]["score"]["mean"] == pytest.approx(evaluations[-1]["score"], rel=1e-6)


@pytest.mark.parametrize("algo", SBX_ALGORITHMS)
def test_a_zero_initialised_sbx_agent_starts_at_zero_control(algo):
    from agents.config import default_hyperparameters
    from agents.factory import make_model, make_vec_env

    venv = make_vec_env(ENV, 2, SHORT, previous_action=True)
    hp = {**default_hyperparameters(algo, ENV), **HP[algo]}
    obs = venv.reset()
    zeroed = make_model(algo, venv, hp, seed=0, tensorboard_log=None, zero_init=True)
    np.testing.assert_array_equal(zeroed.predict(obs, deterministic=True)[0], np.zeros((2, 3), dtype=np.float32))
    random_head = make_model(algo, venv, hp, seed=0, tensorboard_log=None)
    assert np.abs(random_head.predict(obs, deterministic=True)[0]).max() > 1e-4  # the check can fail


def test_a_sweep_of_the_sbx_algorithms_retries_a_killed_trial_from_its_checkpoint(tmp_path):
    pytest.importorskip("ray")  # the [distributed] extra, which CI installs
    import ray

    from agents import sweep
    from agents.sweep.runner import FAULT_FILE

    spec = {
        "name": "sbx",
        "grid": {"algo": list(SBX_ALGORITHMS)},
        "train": {
            **{key: value for key, value in RUN.items() if key != "no_residual"},
            "residual": False,
            "seed": 0,
            "env_kwargs": SHORT,
            "hp": HP,
        },
        "evaluate": {"policies": ["zero"], "episodes": 2, "seed": 20000, "no_plots": True},
        "ray": {"cpus_per_trial": 1, "max_retries": 1},
    }
    sweep.check_spec(spec)
    out = tmp_path / "sweep"
    (out / "sbx_crossq").mkdir(parents=True)
    (out / "sbx_crossq" / FAULT_FILE).touch()  # its train.py exits hard after its first checkpoint, once
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        rows = {row["trial"]: row for row in sweep.run_sweep(spec, out, echo=lambda line: None)}
    finally:
        ray.shutdown()
    assert {name: row["status"] for name, row in rows.items()} == dict.fromkeys(SBX_ALGORITHMS, "done")
    assert rows["sbx_crossq"]["attempts"] == 2
    log = (out / "sbx_crossq" / "train.log").read_text()
    assert "exiting hard after the checkpoint at step 32" in log and "from step 32 (step_000000000032)" in log
    for algo in SBX_ALGORITHMS:
        assert json.loads((out / algo / "summary.json").read_text())["timesteps"] == 128
        scores = json.loads((out / algo / "eval" / "summary.json").read_text())["policies"]
        assert set(scores) == {"zero", "adaptive", algo} and np.isfinite(rows[algo]["score"])


def test_without_the_extra_train_py_names_it_in_one_line_and_writes_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "sbx", None)  # as if the [jax] extra were not installed: import and find_spec fail
    out = tmp_path / "run"
    with pytest.raises(SystemExit) as exit_:
        train.main(["--algo", "sbx_crossq", "--no-residual", "--env", ENV, "--out", str(out), "--no-progress"])
    assert exit_.value.code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith("train.py: error: --algo sbx_crossq needs the [jax] extra (missing: sbx)"), lines[0]
    assert 'pip install -e ".[jax]"' in lines[0]
    assert not out.exists()
