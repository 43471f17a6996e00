"""Sweeps on Ray: grid expansion and checks, a tiny sweep on the local Ray with a trial killed
after its first checkpoint and resumed, a rerun that skips finished trials, an interrupted
sweep picked up by rerunning it, and a tiny Ray Tune search."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("ray")
pytest.importorskip("yaml")

from agents import sweep  # noqa: E402
from agents.checkpoints import find_checkpoints  # noqa: E402
from agents.cli import train  # noqa: E402
from agents.sweep.runner import FAULT_FILE  # noqa: E402

SWEEPS = Path(__file__).resolve().parents[2] / "sweeps"


def _spec(name: str, **extra) -> dict:
    """Two residual trials of 256 steps on 30-step episodes (tests/agents/test_agents.py's fast settings)."""
    spec = {
        "name": name,
        "grid": {"algo": ["ppo", "sac"]},
        "train": {
            "env": "RiserVessel3D-v1",
            "residual": True,
            "seed": 0,
            "timesteps": 256,
            "n_envs": 2,
            "eval_freq": 128,
            "eval_episodes": 2,
            "checkpoint_freq": 128,
            "env_kwargs": {"max_episode_steps": 30},
            "hp": {
                "ppo": {"n_steps": 64, "batch_size": 64, "n_epochs": 2},
                "sac": {"learning_starts": 64, "batch_size": 64, "buffer_size": 2000},
            },
        },
        "evaluate": {"policies": ["zero", "adaptive"], "episodes": 2, "seed": 20000, "no_plots": True},
        "ray": {"cpus_per_trial": 1, "max_retries": 1},
    }
    spec.update(extra)
    sweep.check_spec(spec)
    return spec


@pytest.fixture(scope="module")
def local_ray():
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def _inject_fault(trial_dir: Path) -> None:
    """The trial's training process will exit hard after its first checkpoint, once (the
    runner's test-only hook, ``agents.sweep.runner.FAULT_FILE``)."""
    trial_dir.mkdir(parents=True)
    (trial_dir / FAULT_FILE).touch()


def _checkpoint_steps(run_dir: Path) -> list[int]:
    return sorted(c.steps for c in find_checkpoints(run_dir / "checkpoints"))


# ---------------------------------------------------------------------------------------------
# no Ray needed


def test_committed_sweep_files_expand_into_named_checked_trials():
    results = sweep.load_spec(SWEEPS / "results.yaml")
    trials = sweep.expand_trials(results, "/tmp/never")
    assert len(trials) == 2 * 2 * 2 * 3
    names = [t["name"] for t in trials]
    assert len(set(names)) == len(names)
    assert names[:4] == [
        "RiserVessel3D-v1_ppo_plain_s0",
        "RiserVessel3D-v1_ppo_plain_s1",
        "RiserVessel3D-v1_ppo_plain_s2",
        "RiserVessel3D-v1_ppo_residual_s0",
    ]
    assert names == [t["name"] for t in sweep.expand_trials(results, "/tmp/never")]  # deterministic
    last = trials[-1]
    assert last["dir"] == "/tmp/never/RiserVessel3DRandom-v1_sac_residual_s2"
    assert last["evaluate"] == {
        "policies": ["zero", "pd", "sgn", "adaptive", "adaptive_pd"],
        "episodes": 20,
        "seed": 20000,
        "no_plots": False,
        "env_kwargs": {},
    }
    args = train.parse_args(sweep.train_argv(last["train"], last["hp"], Path(last["dir"])))
    assert (args.algo, args.env, args.residual, args.seed, args.timesteps, args.n_envs) == (
        "sac",
        "RiserVessel3DRandom-v1",
        True,
        2,
        50_000,
        8,
    )
    committed = sorted(SWEEPS.glob("*.yaml"))
    assert len(committed) >= 12
    for path in committed:  # every committed file loads, is named after itself, and its trials pass train.py's checks
        spec = sweep.load_spec(path)
        assert spec["name"] == path.stem
        assert sweep.expand_trials(spec, "/tmp/never")


@pytest.mark.parametrize(
    "change, message",
    [
        ({"grid": {"algo": ["dqn"]}}, "--algo must be one of"),
        ({"grid": {"algo": ["ppo"], "hp.learning_rat": [1e-3]}}, "--hp expects key=value"),
        ({"grid": {"algo": ["ppo"], "seed": [0]}}, "both in grid and train"),
        ({"grid": {"algo": ["ppo"], "sed": [0]}}, "unknown key 'sed'"),
        ({"grid": {"algo": []}}, "non-empty list"),
        ({"evaluate": {"episodes": 2, "seeds": 1}}, "unknown key 'seeds'"),
        ({"_test_fault": ["ppo"]}, "unknown key '_test_fault'"),
        ({"grid": {"algo": ["ppo"], "hp.gamma": [2.0]}}, "--hp gamma must be in (0, 1]"),
        ({"grid": {"algo": ["ppo"], "hp.net_arch": [[-1]]}}, "--hp net_arch must be one or more layer sizes"),
        ({"train": {"env_kwargs": {"n_elements": 3}}}, "n_elements must be an integer in [4, 10000]"),
    ],
)
def test_bad_sweep_files_fail_before_any_work(tmp_path, change, message):
    spec = {**_spec("bad"), **change}
    with pytest.raises(sweep.SpecError, match=re.escape(message)):
        sweep.check_spec(spec)
        sweep.run_sweep(spec, tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_the_package_does_not_import_ray_or_yaml():
    code = (
        "import sys, riser_gym, baselines, agents, agents.factory, train, evaluate; "
        "print(sorted({'ray', 'yaml'} & set(sys.modules)))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        cwd=Path(__file__).resolve().parents[2],
    )
    assert out.stdout.strip() == "[]"


# ---------------------------------------------------------------------------------------------
# on the local Ray


def test_sweep_retries_a_killed_trial_from_its_checkpoint_and_skips_finished_ones(tmp_path, local_ray):
    spec = _spec("killed")
    out = tmp_path / "sweep"
    _inject_fault(out / "sac")  # sac exits hard after its first checkpoint, once
    lines: list[str] = []
    rows = {r["trial"]: r for r in sweep.run_sweep(spec, out, echo=lines.append)}
    assert {name: r["status"] for name, r in rows.items()} == {"ppo": "done", "sac": "done"}
    assert (rows["ppo"]["attempts"], rows["sac"]["attempts"]) == (1, 2)

    killed = out / "sac"
    log = (killed / "train.log").read_text()
    assert "exiting hard after the checkpoint at step 128" in log  # the first attempt died mid-way
    assert "resuming" in log and "from step 128 (step_000000000128)" in log  # the retry took its checkpoint
    assert "--resume" in log.splitlines()[[i for i, x in enumerate(log.splitlines()) if "attempt 2" in x][0]]
    assert json.loads((killed / "summary.json").read_text())["timesteps"] == 256
    assert _checkpoint_steps(killed) == [128]  # rollouts start at 0, 128 (SAC: every step); the run ends at 256
    for name in ("ppo", "sac"):
        summary = json.loads((out / name / "eval" / "summary.json").read_text())
        assert summary["seeds"] == [20000, 20001]
        assert set(summary["policies"]) == {"zero", "adaptive", name}
        assert rows[name]["score"] == summary["policies"][name]["score"]["mean"] > 0
        assert rows[name]["adaptive_score"] == summary["policies"]["adaptive"]["score"]["mean"]
        assert (out / name / "eval.log").is_file()

    table = (out / "summary.md").read_text()
    assert "| sac | done | 2 | 256 |" in table and "vs adaptive" in table
    assert len((out / "summary.csv").read_text().strip().splitlines()) == 3
    assert any(line.startswith("| ppo | done") for line in lines)  # the live table

    before = {name: (out / name / "train.log").read_text() for name in ("ppo", "sac")}
    again = sweep.run_sweep(spec, out, echo=lines.append)
    assert [r["status"] for r in again] == ["done (earlier)", "done (earlier)"]
    assert {name: (out / name / "train.log").read_text() for name in ("ppo", "sac")} == before
    assert not (out / "ppo" / "eval.partial").exists()


def test_an_interrupted_sweep_loses_nothing_when_rerun(tmp_path, local_ray):
    spec = _spec("interrupted", grid={"algo": ["ppo"]}, ray={"max_retries": 0})
    out = tmp_path / "sweep"
    _inject_fault(out / "ppo")
    (row,) = sweep.run_sweep(spec, out, echo=lambda line: None)
    assert row["status"] == "failed" and "exited with 75" in row["error"]
    assert row["timesteps"] == "128 (checkpoint)"
    assert "failed" in (out / "summary.md").read_text()
    assert not (out / "ppo" / "eval").exists()

    (row,) = sweep.run_sweep(spec, out, echo=lambda line: None)  # the same command again
    assert row["status"] == "done" and row["attempts"] == 2 and row["timesteps"] == 256
    assert "from step 128 (step_000000000128)" in (out / "ppo" / "train.log").read_text()


def test_tune_search_writes_the_best_config_and_restores(tmp_path, local_ray):
    spec = _spec("search", grid={"algo": ["ppo"]})
    spec["train"]["timesteps"] = 128
    space = {"alpha": {"uniform": [0.05, 0.5]}, "hp.learning_rate": {"loguniform": [1e-4, 1e-3]}}
    spec["search"] = {"num_samples": 2, "seed": 0, "space": space}
    sweep.check_spec(spec)
    out = tmp_path / "search"
    best = sweep.run_search(spec, out, echo=lambda line: None)
    (entry,) = best["best"]
    assert entry["params"] == {"algo": "ppo"} and 0.05 <= entry["alpha"] <= 0.5
    assert set(entry["hp"]) == {"learning_rate"} and entry["score"] > 0
    assert json.loads((out / "best_config.json").read_text()) == best
    trials = sorted((out / "trials").iterdir())
    assert len(trials) == 2 and all((t / "eval" / "summary.json").is_file() for t in trials)
    config = json.loads((trials[0] / "config.json").read_text())
    assert config["residual"] and config["alpha"] != 0.2

    # the best config feeds a sweep's residual trials
    feed = _spec("fed", tuned=str(out / "best_config.json"), grid={"algo": ["ppo", "sac"]})
    ppo, sac = sweep.expand_trials(feed, tmp_path / "fed")
    assert ppo["train"]["alpha"] == entry["alpha"]
    assert ppo["hp"]["learning_rate"] == entry["hp"]["learning_rate"] and sac["tuned"] is None

    logs = {t.name: (t / "train.log").read_text() for t in trials}
    again = sweep.run_search(spec, out, echo=lambda line: None)  # restored: nothing retrained
    assert again["best"] == best["best"]
    assert {t.name: (t / "train.log").read_text() for t in trials} == logs
