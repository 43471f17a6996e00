"""Running trials: one trial in a child process (inside a Ray worker), and a grid on Ray."""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

from agents.rundir import CONFIG, EVALUATION_DIR, EVALUATION_LOG, PARTIAL_EVALUATION_DIR, TRAIN_LOG, TRIAL_RECORD
from agents.sweep.summary import (
    _ATTEMPT,
    _attempts,
    _training_done,
    is_done,
    markdown_header,
    markdown_row,
    trial_row,
    write_summary,
)
from agents.sweep.trials import evaluate_argv, expand_trials, sweep_out_dir, train_argv

#: Test-only (tests/agents/test_sweep.py): a trial directory holding this file has its training
#: process exit hard (``os._exit``) right after its first checkpoint, as a killed machine would;
#: the file is deleted as it fires, so the retry runs normally.
FAULT_FILE = ".test_exit_after_first_checkpoint"
_PARENT_ENV = "RISER_SWEEP_PARENT_PID"
_RUN_DIR_ENV = "RISER_SWEEP_RUN_DIR"


class TrialError(RuntimeError):
    """A trial's train.py or evaluate.py exited with an error (Ray retries it)."""


def _run_logged(argv: list[str], log: Path, threads: int, run_dir: Path) -> None:
    """Run ``python <argv>`` through :func:`child_main`, appending stdout and stderr to ``log``."""
    env = dict(os.environ)
    threads_text = str(threads)
    env.update(
        OMP_NUM_THREADS=threads_text, MKL_NUM_THREADS=threads_text, NUMBA_NUM_THREADS=threads_text, PYTHONUNBUFFERED="1"
    )
    env[_PARENT_ENV] = str(os.getpid())
    env[_RUN_DIR_ENV] = str(run_dir)
    command = [sys.executable, "-c", "import agents.sweep as s; s.child_main()", *argv]
    with open(log, "a") as handle:
        stamp = time.strftime("%Y-%m-%d %H:%M:%S")
        host = socket.gethostname()
        handle.write(f"{_ATTEMPT}{_attempts(log) + 1} at {stamp} on {host}: python -m {' '.join(argv)}\n")
        handle.flush()
        process = subprocess.Popen(command, stdout=handle, stderr=subprocess.STDOUT, env=env)
        try:
            code = process.wait()
        finally:  # cancelled or interrupted: take the child down with us
            if process.poll() is None:
                process.kill()
                process.wait()
    if code != 0:
        raise TrialError(
            f"{argv[0]} exited with {code} (signal {-code})" if code < 0 else f"{argv[0]} exited with {code}; see {log}"
        )


def child_main() -> None:
    """Entry point of a trial's child process: ``python -c ... <script> <args>``.

    Dies with its parent (Linux ``PR_SET_PDEATHSIG``), then runs the script as ``__main__``.
    Test-only: if the trial directory holds :data:`FAULT_FILE`, it exits hard right after its
    first checkpoint (and deletes the file, so that the retry runs normally)."""
    import runpy

    if sys.platform.startswith("linux"):
        import ctypes

        ctypes.CDLL(None).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG = 1
        if str(os.getppid()) != os.environ.get(_PARENT_ENV, str(os.getppid())):
            os._exit(1)  # the parent died before prctl took effect
    fault = Path(os.environ.get(_RUN_DIR_ENV, "/nonexistent"), FAULT_FILE)
    if fault.is_file():
        from agents import checkpoints

        original = checkpoints.write_checkpoint

        def write_then_die(*args, **kwargs):
            written = original(*args, **kwargs)
            fault.unlink()
            print(f"sweep test fault: exiting hard after the checkpoint at step {written.steps}", flush=True)
            os._exit(75)

        checkpoints.write_checkpoint = write_then_die
    module = sys.argv[1]
    sys.argv = [module.rsplit(".", 1)[-1] + ".py", *sys.argv[2:]]
    runpy.run_module(module, run_name="__main__", alter_sys=True)


def run_trial(trial: dict, threads: int = 1) -> dict:
    """Bring one trial to done from wherever its files stand; return its summary row."""
    run_dir = Path(trial["dir"])
    if is_done(run_dir):
        return trial_row(trial, ran=False)
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / TRIAL_RECORD).write_text(json.dumps(trial, indent=1))
    start = time.perf_counter()
    if not _training_done(run_dir):
        if (run_dir / CONFIG).is_file():  # train.py sets aside checkpoints a kill cut short
            argv = ["agents.cli.train", "--resume", str(run_dir), "--no-progress"]
        else:
            argv = ["agents.cli.train", *train_argv(trial["train"], trial["hp"], run_dir)]
        _run_logged(argv, run_dir / TRAIN_LOG, threads, run_dir)
    partial = run_dir / PARTIAL_EVALUATION_DIR
    shutil.rmtree(partial, ignore_errors=True)
    _run_logged(["agents.cli.evaluate", *evaluate_argv(trial)], run_dir / EVALUATION_LOG, threads, run_dir)
    shutil.rmtree(run_dir / EVALUATION_DIR, ignore_errors=True)
    partial.replace(run_dir / EVALUATION_DIR)  # done, atomically
    return trial_row(trial, ran=True, wall_s=time.perf_counter() - start)


# ---------------------------------------------------------------------------------------------
# Ray


def init_ray(address: str | None = None, num_cpus: int | None = None) -> bool:
    """Start (or join) Ray unless it is already up; return whether this call started it."""
    import ray

    if ray.is_initialized():
        return False
    if address:
        ray.init(address=address)
    else:
        ray.init(num_cpus=num_cpus, include_dashboard=False)
    return True


def _error_text(error: Exception) -> str:
    lines = [line for line in str(error).strip().splitlines() if line.strip()]
    return lines[-1][:200] if lines else type(error).__name__


def run_sweep(
    spec: dict, out: str | Path | None = None, address: str | None = None, num_cpus: int | None = None, echo=print
) -> list[dict]:
    """Run every trial of ``spec`` that is not done, as Ray tasks, printing a table row as each
    finishes and rewriting ``<sweep_out>/summary.md``/``.csv``; return the rows."""
    trials = expand_trials(spec, out)
    sweep_out = sweep_out_dir(spec, out)
    sweep_out.mkdir(parents=True, exist_ok=True)
    (sweep_out / "sweep.json").write_text(json.dumps({**spec, "trials": [t["name"] for t in trials]}, indent=1))
    rows = {t["name"]: trial_row(t, ran=False) for t in trials}
    todo = [t for t in trials if not is_done(Path(t["dir"]))]
    echo(
        f"sweep {spec['name']}: {len(trials)} trials, {len(trials) - len(todo)} done earlier, "
        f"{len(todo)} to run -> {sweep_out}"
    )
    write_summary(list(rows.values()), sweep_out, spec)
    if not todo:
        return list(rows.values())
    import ray

    started = init_ray(address, num_cpus)
    ray_opts = spec.get("ray", {})
    cpus = ray_opts.get("cpus_per_trial", 1)
    task = ray.remote(run_trial).options(
        num_cpus=cpus, max_retries=ray_opts.get("max_retries", 3), retry_exceptions=True
    )
    pending = {task.remote(t, cpus): t for t in todo}
    for t in todo:
        rows[t["name"]]["status"] = "queued"
    echo(markdown_header())
    try:
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                trial = pending.pop(ref)
                try:
                    rows[trial["name"]] = ray.get(ref)
                except (ray.exceptions.RayError, TrialError) as error:
                    rows[trial["name"]] = trial_row(trial, status="failed", error=_error_text(error))
                echo(markdown_row(rows[trial["name"]]))
                write_summary(list(rows.values()), sweep_out, spec)
    except KeyboardInterrupt:
        echo("sweep interrupted: cancelling the running trials; rerun the same command to continue")
        for ref in pending:
            ray.cancel(ref, force=True)
        for trial in pending.values():
            rows[trial["name"]] = trial_row(trial, status="interrupted")
        write_summary(list(rows.values()), sweep_out, spec)
        raise
    finally:
        if started:
            ray.shutdown()
    return list(rows.values())
