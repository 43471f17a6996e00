"""The fault suite of bad and adversarial inputs (issue 23's cases, numbered as there): the run
lock raced by two processes, ``--force`` on directories that are not runs, damaged manifests
and configs, extreme env kwargs, evaluate.py's early checks and its outputs, sweeps over stale
or foreign runs, and temporary files left by kills. Each must end in a one-line error naming
the input, or in the correct result, with nothing deleted that the project did not write."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from agents import checkpoints, rundir
from agents.checkpoints import newest_complete, run_lock, verify, write_checkpoint
from agents.cli import train
from tests.limits import HANG_GUARD_S

ROOT = Path(__file__).resolve().parents[2]
ENV = dict(os.environ, OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", NUMBA_NUM_THREADS="1", PYTHONPATH=str(ROOT))
#: A tiny run: PPO, 256 steps, 2 envs.
TINY = [
    "--timesteps",
    "256",
    "--n-envs",
    "2",
    "--eval-freq",
    "256",
    "--eval-episodes",
    "2",
    "--checkpoint-freq",
    "128",
    "--env-kwargs",
    '{"max_episode_steps": 50}',
    "--no-progress",
    "--hp",
    "n_steps=64",
    "batch_size=64",
    "n_epochs=1",
    "net_arch=8",
]


def _run(script: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, script, *args], cwd=ROOT, env=ENV, capture_output=True, text=True)


def _one_line_error(result: subprocess.CompletedProcess, script: str) -> str:
    """The stderr of a refused command: one line, no traceback, a non-zero exit."""
    assert result.returncode != 0, result.stdout
    err = result.stderr.strip()
    assert "Traceback" not in err, err
    assert len(err.splitlines()) == 1 and err.startswith(f"{script}: error:"), err
    return err


# ---------------------------------------------------------------------------------------------
# 1. the run lock


_RACER = textwrap.dedent(
    """
    import os, sys, time
    from agents.checkpoints import RunLocked, run_lock
    run_dir, inside, log, seconds = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
    # a start line: both racers race for the same seconds, however long each took to import
    open(os.path.join(os.path.dirname(log), f"ready-{os.getpid()}"), "w").close()
    while len([n for n in os.listdir(os.path.dirname(log)) if n.startswith("ready-")]) < 2:
        time.sleep(0.001)
    held = overlaps = 0
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        try:
            with run_lock(run_dir, say=lambda message: None):
                try:
                    fd = os.open(inside, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
                    os.close(fd)
                except FileExistsError:
                    overlaps += 1
                    continue
                held += 1
                os.unlink(inside)
        except RunLocked:
            pass
    with open(log, "a") as handle:
        handle.write(f"{held} {overlaps}\\n")
    """
)


def test_1_two_processes_racing_for_the_lock_never_hold_it_together(tmp_path):
    racers = [
        subprocess.Popen(
            [sys.executable, "-c", _RACER, str(tmp_path), str(tmp_path / "inside"), str(tmp_path / "log"), "6"],
            cwd=ROOT,
            env=ENV,
        )
        for _ in range(2)
    ]
    assert [racer.wait(timeout=HANG_GUARD_S) for racer in racers] == [0, 0]
    counts = [tuple(map(int, line.split())) for line in (tmp_path / "log").read_text().splitlines()]
    assert len(counts) == 2
    assert all(held > 0 for held, _ in counts)  # both took the lock, many times
    assert sum(overlaps for _, overlaps in counts) == 0
    assert not (tmp_path / checkpoints.LOCK).exists()


def test_1_a_half_written_lock_of_a_live_holder_is_not_taken_over(tmp_path):
    """The lock's content is only for messages: while a process holds the flock, an empty or
    partial file still refuses every other process."""
    holder = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, time\nfrom agents.checkpoints import run_lock\n"
            "with run_lock(sys.argv[1]):\n    open(sys.argv[1] + '/.lock', 'w').close()\n"
            "    print('held', flush=True)\n    time.sleep(3600)",  # killed below, once the test is done
            str(tmp_path),
        ],
        cwd=ROOT,
        env=ENV,
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert holder.stdout.readline().strip() == "held"
        assert (tmp_path / checkpoints.LOCK).read_text() == ""
        with pytest.raises(checkpoints.RunLocked, match="in use by another process"):
            with run_lock(tmp_path, say=lambda message: None):
                pass
    finally:
        holder.kill()
        holder.wait()
    with run_lock(tmp_path, say=lambda message: None):  # its holder gone, the lock is free
        pass


# ---------------------------------------------------------------------------------------------
# 3. manifests


def _parts():
    return {"model.zip": lambda p: p.write_bytes(b"z" * 100), "env.pkl": lambda p: p.write_bytes(b"e")}


@pytest.mark.parametrize(
    "manifest, reason",
    [
        ({"format": 1, "steps": 200, "files": []}, "manifest field 'files' must map"),
        ({"format": 1, "steps": 200, "files": {}}, "manifest field 'files' must map"),
        ({"model.zip": 5}, "manifest field 'format' must be 1"),
        ({"format": 1, "steps": 200, "files": {"model.zip": 5}}, "'files.model.zip' must be an object"),
        ({"format": 1, "steps": 200, "files": {"model.zip": {"size": 100}}}, "'files.model.zip.sha256' must be 64"),
        ({"format": 1, "steps": 200, "files": {"model.zip": {"sha256": "0" * 64}}}, "'files.model.zip.size' must"),
        ({"format": 1, "steps": "200", "files": {"a": 1}}, "manifest field 'steps' must be 200"),
        ({"format": 1, "steps": 200, "files": {"../x": {"size": 1, "sha256": "0" * 64}}}, "not a part's file name"),
        ([1, 2], "the manifest must be a JSON object"),
    ],
)
def test_3_a_structurally_wrong_manifest_is_set_aside_like_a_truncated_one(tmp_path, manifest, reason):
    folder = tmp_path / "checkpoints"
    write_checkpoint(folder, 100, _parts())
    newest = write_checkpoint(folder, 200, _parts())
    (newest.path / checkpoints.MANIFEST).write_text(json.dumps(manifest))
    assert reason in verify(newest)
    found, incomplete = newest_complete(folder)
    assert found.steps == 100 and [path.name for path, _ in incomplete] == [newest.path.name]


def test_3_a_manifest_without_a_required_part_is_incomplete(tmp_path):
    newest = write_checkpoint(tmp_path, 100, {"env.pkl": lambda p: p.write_bytes(b"e")})
    assert verify(newest) is None
    assert verify(newest, required=("model.zip", "env.pkl")) == "the manifest lists no model.zip"
    (newest.path / checkpoints.MANIFEST).write_bytes(b"\xff\xfe binary")
    assert verify(newest).startswith("unreadable manifest")


# ---------------------------------------------------------------------------------------------
# 4. config.json, trial.json


@pytest.mark.parametrize(
    "content, message",
    [
        ("", "config.json: not a run's config (JSON) (Expecting value"),
        ("{}", "config.json: field 'algo' is missing"),
        ("[]", "config.json: a run's config is a JSON object, got list"),
        ("\xff", "config.json: not a run's config (JSON)"),
    ],
)
def test_4_a_corrupt_config_is_one_line_naming_the_file(tmp_path, content, message):
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    (run_dir / "config.json").write_bytes(content.encode("latin-1"))
    err = _one_line_error(_run("train.py", "--resume", str(run_dir)), "train.py")
    assert message in err and str(run_dir / "config.json") in err
    (run_dir / "final_model.zip").write_bytes(b"PK")
    evaluated = _run("evaluate.py", "--policies", "zero", str(run_dir), "--out", str(tmp_path / "e"))
    err = _one_line_error(evaluated, "evaluate.py")
    assert message in err
    assert not (tmp_path / "e").exists()


def test_4_a_config_field_of_the_wrong_type_is_named(tmp_path):
    config = {key: None for key in rundir.REQUIRED_FIELDS}
    with pytest.raises(rundir.RunConfigError, match="field 'algo' must be a string, got None"):
        rundir.check_run_config(config, "x/config.json")


# ---------------------------------------------------------------------------------------------
# 2, 8. --force and temporary files


def _foreign_tree(run_dir: Path) -> None:
    (run_dir / "checkpoints").mkdir(parents=True)
    (run_dir / "tb").mkdir()
    (run_dir / "config.json").write_text(json.dumps({"app": "something else"}))
    (run_dir / "checkpoints" / "weights_of_another_project.bin").write_bytes(b"w" * 10)
    (run_dir / "tb" / "mylog").write_text("log")


def test_2_force_refuses_a_directory_that_is_not_a_run_and_deletes_nothing(tmp_path):
    run_dir = tmp_path / "data"
    _foreign_tree(run_dir)
    before = sorted(str(p.relative_to(run_dir)) for p in run_dir.rglob("*"))
    err = _one_line_error(_run("train.py", *TINY, "--out", str(run_dir), "--force"), "train.py")
    assert "weights_of_another_project.bin" in err and "refusing to delete" in err
    assert sorted(str(p.relative_to(run_dir)) for p in run_dir.rglob("*")) == before
    # only the config: not a run's
    (run_dir / "checkpoints" / "weights_of_another_project.bin").unlink()
    (run_dir / "tb" / "mylog").unlink()
    err = _one_line_error(_run("train.py", *TINY, "--out", str(run_dir), "--force"), "train.py")
    assert "config.json is not the config of a riser-gym run" in err
    assert (run_dir / "config.json").is_file()
    # a foreign file beside a run
    (run_dir / "config.json").unlink()
    (run_dir / "notes.txt").write_text("mine")
    assert rundir.foreign_entries(run_dir) == [run_dir / "notes.txt"]


def test_2_8_force_and_resume_clear_a_runs_own_files_and_stale_temporaries(tmp_path):
    run_dir = tmp_path / "run"
    done = _run("train.py", *TINY, "--out", str(run_dir))
    assert done.returncode == 0, done.stderr
    assert (run_dir / rundir.MARKER).is_file()
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    for name in ("best_model.zip", "config.json"):
        (run_dir / f".tmp-{dead.pid}-{name}").write_bytes(b"half")
    live = run_dir / f".tmp-{os.getpid()}-summary.json"  # a live process's write in progress
    live.write_text("{")
    resumed = _run("train.py", "--resume", str(run_dir))
    assert resumed.returncode == 0, resumed.stderr
    assert not (run_dir / f".tmp-{dead.pid}-best_model.zip").exists() and live.exists()
    assert f".tmp-{dead.pid}-config.json, left by a process that is gone" in resumed.stdout
    (run_dir / f".tmp-{dead.pid}-config.json").write_bytes(b"half")
    live.unlink()
    forced = _run("train.py", *TINY, "--out", str(run_dir), "--force")
    assert forced.returncode == 0, forced.stderr
    assert not list(run_dir.glob(".tmp-*"))
    # a run from before the marker (its config.json is a run's) is still a run
    (run_dir / rundir.MARKER).unlink()
    assert rundir.is_run_directory(run_dir) and rundir.foreign_entries(run_dir) == []


# ---------------------------------------------------------------------------------------------
# 5. env kwargs


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"control_dt": 1e300}, "control_dt must be a finite number in"),
        ({"control_dt": 10**30}, "control_dt must be a finite number in"),
        ({"control_dt": 0.1234567}, "control_dt=0.1234567 s must be a whole multiple"),
        ({"displacement_limit": 1e300}, "displacement_limit must be a finite number in"),
        ({"horizon_steps": 10**30}, "horizon_steps must be an integer in [1, 1000000000]"),
        ({"max_episode_steps": 10**30}, "max_episode_steps must be an integer in [1, 1000000000]"),
        ({"n_elements": 10**30}, "n_elements must be an integer in [4, 10000]"),
        ({"observation_window": 10**30}, "observation_window must be an integer in [1, 10000]"),
        ({"displacement_weight": 1e300}, "displacement_weight must be a finite number in"),
        ({"force_limits": [1e300, 1, 1]}, "force_limits must be a finite number in"),
        ({"randomization": {"n_axial_modes": 10**6}}, "DomainRandomization.n_axial_modes must be an integer in [1,"),
        ({"randomization": {"n_transverse_modes": 10**6}}, "n_transverse_modes must be an integer in [1,"),
        ({"randomization": {"top_offset": [-1e300, 1e300]}}, "DomainRandomization.top_offset"),
        ({"displacement_noise": 1e300}, "displacement_noise must be a finite number in"),
    ],
)
def test_5_extreme_env_kwargs_are_refused_at_construction_naming_the_parameter(kwargs, message):
    from riser_gym.envs.sb3 import make_sb3_vec_env

    with pytest.raises(ValueError) as error:
        make_sb3_vec_env("RiserVessel3D-v1", 1, **kwargs)  # every kwarg reaches the task (the id fixes none)
    assert message in str(error.value)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ('{"control_dt": 1e300}', "control_dt must be a finite number in"),
        ('{"displacement_limit": 1e300}', "displacement_limit must be a finite number in"),
        ('{"horizon_steps": 1000000000000000000000000000000}', "horizon_steps must be an integer in"),
    ],
)
def test_5_train_refuses_extreme_env_kwargs_before_writing_anything(tmp_path, capsys, kwargs, message):
    out = tmp_path / "run"
    with pytest.raises(SystemExit) as exit_info:
        train.main(["--env-kwargs", kwargs, "--out", str(out), "--no-progress"])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_5_the_env_refuses_a_complex_action_and_non_dict_options():
    import gymnasium as gym
    import numpy as np

    import riser_gym  # noqa: F401

    env = gym.make("RiserVessel3D-v1")
    with pytest.raises(ValueError, match="options must be a dict"):
        env.reset(seed=0, options=[("displacement", None)])
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action must be real"):
        env.step(np.array([0.5 + 1j, 0.0, 0.0]))
    vec = gym.make_vec("RiserVessel3D-v1", num_envs=2)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match="action must be real"):
        vec.step(np.zeros((2, 3), dtype=complex))


def test_5_a_non_finite_crash_leaves_no_nan_in_info():
    import numpy as np

    from riser_gym.envs.riser_env import RiserVesselEnv

    env = RiserVesselEnv()
    env.reset(seed=0)
    env.task.sim._x[:, :, :] = np.nan  # as if the integration had blown up everywhere
    _, reward, terminated, _, info = env.step(np.zeros(3))
    assert terminated and info["termination_code"] == 2
    for key, value in info.items():
        assert np.isfinite(value).all(), key
    limit = env.config.displacement_limit
    assert info["mean_square_displacement"] == limit**2 and info["max_displacement"] == limit
    assert np.isfinite(reward)


# ---------------------------------------------------------------------------------------------
# 6. evaluate.py


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("inputs") / "ref"
    done = _run("train.py", *TINY, "--out", str(out))
    assert done.returncode == 0, done.stderr
    return out


@pytest.mark.parametrize(
    "manifest",
    [
        lambda steps: {"format": 1, "steps": steps, "files": []},
        lambda steps: {"model.zip": 5},
        lambda steps: {"format": 1, "steps": steps, "files": {"model.zip": {"size": 5}}},
        lambda steps: {"format": 1, "steps": steps, "files": {}},
    ],
)
def test_3_resume_sets_aside_a_newest_checkpoint_with_a_wrong_manifest(tiny_run, tmp_path, manifest):
    import shutil

    run_dir = tmp_path / "run"
    shutil.copytree(tiny_run, run_dir)
    for name in ("summary.json", "final_model.zip"):  # as if killed before the end
        (run_dir / name).unlink()
    newest, _ = newest_complete(run_dir / "checkpoints")
    (newest.path / checkpoints.MANIFEST).write_text(json.dumps(manifest(newest.steps)))
    resumed = _run("train.py", "--resume", str(run_dir))
    assert resumed.returncode == 0, resumed.stderr
    assert f"setting aside {newest.path.name}: malformed manifest" in resumed.stdout
    assert (run_dir / "checkpoints" / "broken" / newest.path.name).is_dir()
    assert "resuming" in resumed.stdout or "starting from scratch" in resumed.stdout
    assert json.loads((run_dir / "summary.json").read_text())["timesteps"] == 256


def test_5_resume_refuses_extreme_env_kwargs_in_a_runs_config(tiny_run, tmp_path):
    import shutil

    run_dir = tmp_path / "run"
    shutil.copytree(tiny_run, run_dir)
    (run_dir / "summary.json").unlink()
    config = json.loads((run_dir / "config.json").read_text())
    config["env_kwargs"] = {"control_dt": 1e300}
    (run_dir / "config.json").write_text(json.dumps(config))
    before = sorted(str(p) for p in run_dir.rglob("*"))
    err = _one_line_error(_run("train.py", "--resume", str(run_dir)), "train.py")
    assert "control_dt must be a finite number in (0, 10]" in err
    assert sorted(str(p) for p in run_dir.rglob("*")) == before


def _files(folder: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


def test_6_bad_seeds_and_kwargs_fail_before_an_earlier_evaluation_is_touched(tmp_path):
    out = tmp_path / "eval"
    common = ["--policies", "zero", "--episodes", "2", "--env-kwargs", '{"max_episode_steps": 20}', "--no-plots"]
    assert _run("evaluate.py", *common, "--out", str(out)).returncode == 0
    before = _files(out)
    assert set(before) == {"episodes.csv", "summary.json", "summary.md"}
    for bad, message in (
        (["--seed", "-1"], "--seed must be in [0, "),
        (["--seed", str(2**32)], "--seed must be in [0, "),
        (["--episodes", "100000"], "--episodes must be in [1, 10000] (the task draws nothing)"),
        (["--env-kwargs", '{"control_dt": 1e300}'], "--env-kwargs: control_dt must be a finite number in"),
        (["--env-kwargs", "{nope"], "--env-kwargs must be a JSON object"),
        (["--env-kwargs", "[1]"], "--env-kwargs must be a JSON object"),
        (["--trace", "pd"], "--trace pd: not among --policies"),
    ):
        err = _one_line_error(_run("evaluate.py", *common, *bad, "--out", str(out)), "evaluate.py")
        assert message in err
        assert _files(out) == before


def test_6_a_damaged_apg_policy_is_refused_before_any_file_is_opened(tmp_path):
    policy = tmp_path / "apg"
    policy.mkdir()
    out = tmp_path / "eval"
    for content, message in (("{", "apg.json: not an APG policy's config"), ('{"hidden": "x"}', "field 'hidden'")):
        (policy / "apg.json").write_text(content)
        err = _one_line_error(_run("evaluate.py", "--policies", str(policy), "--out", str(out)), "evaluate.py")
        assert message in err and not out.exists()
    (policy / "apg.json").write_text('{"hidden": [8]}')
    err = _one_line_error(_run("evaluate.py", "--policies", str(policy), "--out", str(out)), "evaluate.py")
    assert "has no apg.pt" in err and not out.exists()


def test_6_two_policies_with_the_same_basename_keep_both_results(tiny_run, tmp_path):
    import shutil

    twins = [tmp_path / "runs" / "ref", tmp_path / "runs2" / "ref"]
    for twin in twins:
        shutil.copytree(tiny_run, twin)
    out = tmp_path / "eval"
    done = _run(
        "evaluate.py",
        "--policies",
        *map(str, twins),
        "--episodes",
        "2",
        "--env-kwargs",
        '{"max_episode_steps": 50}',
        "--no-plots",
        "--out",
        str(out),
    )
    assert done.returncode == 0, done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["policies"]) == {"runs/ref", "runs2/ref", "adaptive"}
    assert sum("labelled runs2/ref" in note for note in summary["notes"]) == 1
    assert "labelled runs/ref" in done.stdout
    rows = (out / "episodes.csv").read_text().strip().splitlines()
    assert len(rows) == 1 + 3 * 2 and {row.split(",")[0] for row in rows[1:]} == {"runs/ref", "runs2/ref", "adaptive"}


def test_6_a_model_scored_on_another_task_is_noted(tiny_run, tmp_path):
    out = tmp_path / "eval"
    common = ["--policies", str(tiny_run), "--episodes", "2", "--no-plots", "--out", str(out)]
    same = _run("evaluate.py", *common, "--env-kwargs", '{"max_episode_steps": 50}')
    assert same.returncode == 0, same.stderr
    assert "notes" not in json.loads((out / "summary.json").read_text()) and "note:" not in same.stdout
    other = _run("evaluate.py", *common, "--env", "RiserVessel3DRandom-v1", "--env-kwargs", '{"max_episode_steps": 30}')
    assert other.returncode == 0, other.stderr
    (note,) = json.loads((out / "summary.json").read_text())["notes"]
    assert "was trained on RiserVessel3D-v1" in note and "scored on RiserVessel3DRandom-v1" in note
    assert f"note: {note}" in other.stdout


# ---------------------------------------------------------------------------------------------
# 7. sweeps (no Ray needed: every check runs before it starts)


def _sweep_spec(**train) -> dict:
    return {
        "name": "inputs",
        "grid": {"algo": ["ppo"]},
        "train": {
            "env": "RiserVessel3D-v1",
            "residual": True,
            "seed": 0,
            "timesteps": 256,
            "n_envs": 2,
            "env_kwargs": {"max_episode_steps": 50},
            **train,
        },
        "evaluate": {"policies": ["zero"], "episodes": 2, "seed": 20000, "no_plots": True},
    }


def test_7_a_trial_of_other_settings_is_never_reused(tmp_path):
    pytest.importorskip("yaml")
    from agents import sweep

    out = tmp_path / "sweep"
    (trial,) = sweep.expand_trials(_sweep_spec(), out)
    Path(trial["dir"]).mkdir(parents=True)
    Path(trial["dir"], "trial.json").write_text(json.dumps(trial))
    assert [t["name"] for t in sweep.expand_trials(_sweep_spec(), out)] == ["ppo"]  # the same settings: reused
    with pytest.raises(sweep.SpecError, match=r"trial ppo: .* other settings \(train\.seed 1 here, 0 recorded\)"):
        sweep.expand_trials(_sweep_spec(seed=1), out)
    with pytest.raises(sweep.SpecError, match=r"train\.timesteps 512 here, 256 recorded"):
        sweep.run_sweep(_sweep_spec(timesteps=512), out)  # refused before sweep.json or Ray
    assert not (out / "sweep.json").exists()
    Path(trial["dir"], "trial.json").write_text("[1]")
    with pytest.raises(sweep.SpecError, match="is not a trial's record"):
        sweep.expand_trials(_sweep_spec(), out)


def test_7_a_foreign_train_run_at_a_trials_directory_is_detected(tiny_run, tmp_path):
    pytest.importorskip("yaml")
    import shutil

    from agents import sweep

    out = tmp_path / "sweep"
    shutil.copytree(tiny_run, out / "ppo")  # a train.py run: seed 0, other budget and hyperparameters
    with pytest.raises(sweep.SpecError, match=r"trial ppo: .*config.json is a run of other settings"):
        sweep.expand_trials(_sweep_spec(), out)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"name": ".."}, "name must be a directory name"),
        ({"name": "a/b"}, "name must be a directory name"),
        ({"grid": {"algo": ["ppo"], "base": [".."]}}, "--base must be one of"),
        ({"evaluate": {"episodes": 1}}, "trial ppo: evaluate.episodes must be an integer in [2, 10000], got 1"),
        ({"evaluate": {"seed": -5}}, "trial ppo: evaluate.seed must be an integer in [0,"),
        ({"evaluate": {"policies": ["nosuch"]}}, "evaluate.policies: 'nosuch' is neither a baseline"),
        ({"evaluate": {"env_kwargs": {"control_dt": 1e300}}}, "evaluate.env_kwargs: control_dt must be"),
        ({"evaluate": {"no_plots": "yes"}}, "evaluate.no_plots must be true or false"),
    ],
)
def test_7_names_and_the_evaluate_block_are_checked_before_ray(tmp_path, change, message):
    pytest.importorskip("yaml")
    import re

    from agents import sweep

    spec = {**_sweep_spec(), **change}
    with pytest.raises(sweep.SpecError, match=re.escape(message)):
        sweep.check_spec(spec)
        sweep.run_sweep(spec, tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_7_a_trial_name_cannot_leave_the_sweep_folder(tmp_path):
    from agents.sweep import SpecError, make_trial

    for name in ("..", ".", "../x", "/abs", "a/b"):
        with pytest.raises(SpecError, match="trial name must be a directory name"):
            make_trial(_sweep_spec(), {}, tmp_path, name=name)


@pytest.mark.parametrize(
    "content, message",
    [
        (b"grid: {algo: [ppo]\n", "not valid YAML at line"),
        (b"\xff\xfe\x00binary", "not a sweep file (not UTF-8 text)"),
        (b"- a\n- b\n", "a sweep file is a mapping, got list"),
    ],
)
def test_7_a_malformed_sweep_file_is_one_line_naming_it(tmp_path, content, message):
    pytest.importorskip("yaml")
    path = tmp_path / "bad.yaml"
    path.write_bytes(content)
    err = _one_line_error(_run("sweep.py", str(path)), "sweep.py")
    assert message in err and str(path) in err
