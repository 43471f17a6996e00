"""Faults injected into training and evaluation runs: SIGKILL at any point and SIGINT, then
resume; checkpoints cut short or corrupted; a truncated ``evaluations.json``; a second process
on one run directory and stale locks; bad settings and unwritable paths. Each must end in a
clear one-line message, never lose more than the work since the last checkpoint, and a resumed
run must end with the very model of the uninterrupted run."""

from __future__ import annotations

import json
import os
import pickle
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch

from agents import checkpoints
from agents.callbacks import WALL_CLOCK, seeded
from agents.checkpoints import RunLocked, newest_complete, run_lock, verify, write_checkpoint
from agents.cli import evaluate, train
from tests.limits import HANG_GUARD_S

ROOT = Path(__file__).resolve().parents[2]
#: PPO on the random task with everything that carries state across a resume: observation and
#: reward normalisation, gSDE resampled within rollouts, episodes of 50 steps (so that resets,
#: and the random plants they draw, happen while training), evaluations on a grid.
RUN = [
    "--algo",
    "ppo",
    "--no-residual",
    "--env",
    "RiserVessel3DRandom-v1",
    "--normalize",
    "--normalize-reward",
    "--timesteps",
    "6144",
    "--n-envs",
    "4",
    "--eval-freq",
    "1536",
    "--eval-episodes",
    "2",
    "--checkpoint-freq",
    "128",
    "--env-kwargs",
    '{"max_episode_steps": 50}',
    "--no-progress",
    "--hp",
    "n_steps=32",
    "batch_size=64",
    "n_epochs=2",
    "sde_sample_freq=4",
    "net_arch=16,16",
]
ENV = dict(os.environ, OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", NUMBA_NUM_THREADS="1")


def _train(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "train.py", *args], cwd=ROOT, env=ENV, capture_output=True, text=True)


def _parameters(run_dir: Path) -> dict:
    from stable_baselines3 import PPO

    return PPO.load(run_dir / "final_model.zip", device="cpu").get_parameters()


def _equal(a, b) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_equal(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b, strict=True))
    if torch.is_tensor(a):
        return torch.equal(a, b)
    return a == b


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("faults") / "uninterrupted"
    done = _train(*RUN, "--out", str(out))
    assert done.returncode == 0, done.stderr
    return out


def _wait_for_checkpoint(run_dir: Path, after: int, process: subprocess.Popen, timeout: float = HANG_GUARD_S) -> int:
    """Wait until ``run_dir`` has a complete checkpoint newer than ``after``; its step."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        newest, _ = newest_complete(run_dir / "checkpoints")
        if newest is not None and newest.steps > after:
            return newest.steps
        assert process.poll() is None, "the run ended before it could be interrupted"
        time.sleep(0.01)
    raise AssertionError(f"no checkpoint after step {after} within {timeout} s")


def _start(*args: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "train.py", *args],
        cwd=ROOT,
        env=ENV,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


def test_a_run_killed_again_and_again_ends_with_the_uninterrupted_model(uninterrupted, tmp_path):
    out = tmp_path / "killed"
    seen, logs = 0, []
    command = [*RUN, "--out", str(out)]
    for fault in ("SIGKILL", "SIGKILL", "SIGINT", "SIGKILL+corrupt"):
        process = _start(*command)
        seen = _wait_for_checkpoint(out, seen, process)
        process.send_signal(signal.SIGINT if fault == "SIGINT" else signal.SIGKILL)
        log, _ = process.communicate(timeout=HANG_GUARD_S)
        logs.append(log)
        if fault == "SIGINT":  # a checkpoint at the next rollout start, then a clean exit
            assert process.returncode == 128 + signal.SIGINT, log
            assert "checkpoint of step" in log and f"--resume {out}" in log
            seen = newest_complete(out / "checkpoints")[0].steps
        else:
            assert process.returncode == -signal.SIGKILL
        command = ["--resume", str(out), "--no-progress"]
    # the worst case: the newest checkpoint damaged, a half-written one, a truncated evaluations.json
    newest, _ = newest_complete(out / "checkpoints")
    model = newest.part("model.zip")
    model.write_bytes(model.read_bytes()[: model.stat().st_size // 2])
    (out / "checkpoints" / ".tmp-1-999999").mkdir()
    (out / "evaluations.json").write_text('[{"timesteps": 15')
    done = _train("--resume", str(out), "--no-progress")
    assert done.returncode == 0, done.stderr
    assert f"setting aside {newest.path.name}: model.zip is" in done.stdout
    assert (out / "checkpoints" / "broken" / newest.path.name).is_dir()
    assert "resuming" in "".join(logs) + done.stdout
    # the same run as the uninterrupted one, to the last bit
    assert _equal(_parameters(out), _parameters(uninterrupted))
    evaluations = json.loads((out / "evaluations.json").read_text())
    assert seeded(evaluations) == seeded(json.loads((uninterrupted / "evaluations.json").read_text()))
    wall = [e[WALL_CLOCK] for e in evaluations]  # training seconds, summed over the five sessions
    assert 0 < wall[0] and all(a < b for a, b in zip(wall, wall[1:], strict=False)), wall
    assert [e["timesteps"] for e in evaluations] == [1536, 3072, 4608, 6144]  # on the grid, none twice
    assert json.loads((out / "summary.json").read_text())["timesteps"] == 6144  # the budget, exactly
    assert not (out / checkpoints.LOCK).exists()


def test_resuming_a_finished_run_does_nothing_and_conflicting_flags_are_refused(uninterrupted):
    before = (uninterrupted / "final_model.zip").read_bytes()
    done = _train("--resume", str(uninterrupted))
    assert done.returncode == 0 and "finished training (6144 steps): nothing to do" in done.stdout
    assert (uninterrupted / "final_model.zip").read_bytes() == before
    refused = _train("--resume", str(uninterrupted), "--timesteps", "5000", "--algo", "sac", "--seed", "3")
    assert refused.returncode == 2
    assert "--timesteps 5000 (the run has 6144)" in refused.stderr and "--seed 3 (the run has 0)" in refused.stderr
    assert "--algo sac (the run has ppo)" in refused.stderr and "Traceback" not in refused.stderr
    assert _train("--resume", str(uninterrupted), "--force").returncode == 2
    same = _train("--resume", str(uninterrupted), "--seed", "0", "--n-envs", "4")  # agreeing flags are fine
    assert same.returncode == 0, same.stderr


def test_a_second_process_on_a_run_directory_is_refused(uninterrupted, capsys):
    with run_lock(uninterrupted):
        with pytest.raises(SystemExit) as exit_info:
            train.main(["--resume", str(uninterrupted)])
        assert exit_info.value.code == 2
        assert f"is in use by pid {os.getpid()}" in capsys.readouterr().err
        with pytest.raises(RunLocked):
            with run_lock(uninterrupted):
                pass
    assert not (uninterrupted / checkpoints.LOCK).exists()  # released


def test_a_stale_lock_is_taken_over_and_another_hosts_lock_is_not(tmp_path):
    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    lock = tmp_path / checkpoints.LOCK
    lock.write_text(json.dumps({"pid": gone.pid, "host": socket.gethostname(), "started": "1"}))
    said = []
    with run_lock(tmp_path, say=said.append):
        assert json.loads(lock.read_text())["pid"] == os.getpid()
    assert said and f"stale lock of pid {gone.pid}" in said[0]
    lock.write_text(json.dumps({"pid": os.getpid(), "host": "elsewhere", "started": None}))
    with pytest.raises(RunLocked, match="host elsewhere"):
        with run_lock(tmp_path):
            pass


class _Payload:
    def __reduce__(self):  # unpickling this would run code
        return (Path.touch, (Path(os.environ["RISER_FAULT_MARKER"]),))


def test_checkpoints_are_complete_or_set_aside_and_never_unpickled_to_check(tmp_path, monkeypatch):
    marker = tmp_path / "unpickled"
    monkeypatch.setenv("RISER_FAULT_MARKER", str(marker))
    folder = tmp_path / "checkpoints"
    parts = {
        "model.zip": lambda p: p.write_bytes(b"z" * 1000),
        "buffer.pkl": lambda p: p.write_bytes(pickle.dumps(_Payload())),
    }
    for steps in (100, 200, 300):
        write_checkpoint(folder, steps, parts, keep=2)
    assert sorted(p.name for p in folder.iterdir()) == ["step_000000000200", "step_000000000300"]  # keep=2
    newest, incomplete = newest_complete(folder)
    assert newest.steps == 300 and incomplete == []
    (newest.part("buffer.pkl")).write_bytes(b"\x80\x04")  # cut short
    (folder / ".tmp-7-400").mkdir()  # killed while being written
    newest, incomplete = newest_complete(folder)
    assert newest.steps == 200
    size = len(pickle.dumps(_Payload()))
    assert sorted(reason for _, reason in incomplete) == [
        f"buffer.pkl is 2 bytes, the manifest says {size}",
        "cut short while being written",
    ]
    moved = checkpoints.set_aside([path for path, _ in incomplete])
    assert all(p.parent.name == "broken" for p in moved)
    damaged = newest.part("model.zip")
    damaged.write_bytes(b"y" * 1000)  # same size, other bytes
    assert verify(newest) == "model.zip does not match its checksum"
    newest.part("model.zip").unlink()
    assert verify(newest) == "model.zip is missing"
    newest.part(checkpoints.MANIFEST).unlink()
    assert verify(newest).startswith("no manifest")
    assert not marker.exists()  # nothing was unpickled
    with pytest.raises(RuntimeError, match="was not written"):
        write_checkpoint(folder, 500, {"model.zip": lambda p: None})
    assert not list(folder.glob(".tmp-*")) and not (folder / "step_000000000500").exists()


def test_an_atomic_write_cut_short_leaves_the_old_file(tmp_path):
    path = tmp_path / "evaluations.json"
    checkpoints.atomic_write_text(path, "old")

    def killed_half_way(temporary: Path) -> None:
        temporary.write_text("ne")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        checkpoints.atomic_write(path, killed_half_way)
    assert path.read_text() == "old" and sorted(p.name for p in tmp_path.iterdir()) == ["evaluations.json"]


@pytest.mark.parametrize(
    "args, message",
    [
        (["--hp", "gamma=2"], "--hp gamma must be in (0, 1]"),
        (["--hp", "log_std_init=inf"], "--hp log_std_init must be in [-20, 2]"),
        (["--hp", "net_arch=-1"], "--hp net_arch must be one or more layer sizes >= 1"),
        (["--hp", "use_sde=maybe"], "--hp use_sde expects a bool, got 'maybe'"),
        (["--algo", "sac", "--hp", "buffer_size=-1"], "--hp buffer_size must be an integer >= 1 for sac"),
        (["--algo", "sac", "--hp", "ent_coef=often"], "--hp ent_coef must be 'auto'"),
        (["--no-residual", "--no-recipe", "--action-ramp"], "--action-ramp needs --action-repeat > 1"),
        (["--rate-penalty", "nan"], "--rate-penalty must be a finite number >= 0, got nan"),
        (["--no-residual", "--action-scale", "0"], "--action-scale must be in (0, 1], got 0.0"),
        (["--no-residual", "--action-scale", "nan"], "--action-scale must be in (0, 1], got nan"),
        (["--residual", "--action-scale", "0.5"], "--action-scale needs --no-residual"),
        (["--algo", "td3", "--hp", "policy_delay=0"], "--hp policy_delay must be an integer >= 1 for td3"),
        (["--algo", "td3", "--hp", "target_policy_noise=-0.1"], "--hp target_policy_noise must be a finite"),
        (["--env-kwargs", '{"n_elements": 3}'], "n_elements must be an integer in [4, 10000], got 3"),
        (["--env-kwargs", '{"nosuch": 1}'], "unexpected keyword argument 'nosuch'"),
    ],
)
def test_bad_settings_fail_before_any_file_is_written(tmp_path, capsys, args, message):
    out = tmp_path / "run"
    with pytest.raises(SystemExit) as exit_info:
        train.main([*args, "--out", str(out), "--no-progress"])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert message in err and err.startswith("train.py: error:")
    assert not out.exists()


def test_an_impossible_out_is_a_one_line_error(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    for out, message in ((blocker, "is a file, not a directory"), (blocker / "run", "cannot write the run directory")):
        with pytest.raises(SystemExit) as exit_info:
            train.main(["--out", str(out), "--timesteps", "64", "--no-progress"])
        assert exit_info.value.code == 2
        err = capsys.readouterr().err
        assert message in err and len(err.strip().splitlines()) == 1


def test_evaluate_refuses_a_corrupt_model_first_and_keeps_what_it_scored(uninterrupted, tmp_path, capsys):
    corrupt = tmp_path / "corrupt"
    corrupt.mkdir()
    for name in ("config.json", "vecnormalize.pkl"):
        (corrupt / name).write_bytes((uninterrupted / name).read_bytes())
    whole = (uninterrupted / "final_model.zip").read_bytes()
    (corrupt / "final_model.zip").write_bytes(whole[: len(whole) // 2])  # cut short
    out = tmp_path / "eval"
    with pytest.raises(SystemExit):
        evaluate.main(["--policies", "zero", str(corrupt), "--episodes", "2", "--out", str(out), "--no-plots"])
    assert "is not a readable model zip" in capsys.readouterr().err and not out.exists()  # before any work
    # a zip that reads but does not load: the policies scored before it are kept
    import zipfile

    with zipfile.ZipFile(corrupt / "final_model.zip", "w") as archive:
        archive.writestr("data", "{}")
    with pytest.raises(SystemExit):
        evaluate.main(["--policies", "zero", str(corrupt), "--episodes", "2", "--out", str(out), "--no-plots"])
    err = capsys.readouterr().err
    assert "policy" in err and "failed" in err and "1 policies scored before it" in err
    rows = (out / evaluate.PARTIAL).read_text().strip().splitlines()  # an earlier evaluation is never overwritten
    assert len(rows) == 3 and rows[1].startswith("zero,") and not (out / "episodes.csv").exists()
    with pytest.raises(SystemExit):  # an unwritable --out fails before the episodes
        evaluate.main(["--policies", "zero", "--episodes", "2", "--out", str(out / evaluate.PARTIAL / "x")])
    assert "cannot write --out" in capsys.readouterr().err
