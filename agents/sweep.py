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
the trial. This module imports Ray (and PyYAML) only inside the functions that need them;
nothing else in the package imports this module.
"""

from __future__ import annotations

import csv
import hashlib
import itertools
import json
import math
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

from agents.reporting import format_percent

__all__ = [
    "SpecError",
    "TrialError",
    "child_main",
    "expand_trials",
    "load_spec",
    "run_search",
    "run_sweep",
    "run_trial",
    "trial_name",
    "trial_row",
    "write_summary",
]

REFERENCE = "adaptive"
#: Test-only: trials named here exit hard (``os._exit``) right after their first checkpoint on
#: their first attempt, as a killed machine would; a marker file makes it happen once.
FAULT_ENV = "RISER_SWEEP_EXIT_AFTER_FIRST_CHECKPOINT"
FAULT_MARKER = ".fault_injected"
_PARENT_ENV = "RISER_SWEEP_PARENT_PID"
_ATTEMPT = "=== sweep attempt "

TRAIN_KEYS = {
    "algo",
    "env",
    "residual",
    "alpha",
    "history",
    "smoothing",
    "base",
    "normalize",
    "timesteps",
    "seed",
    "n_envs",
    "eval_freq",
    "eval_episodes",
    "eval_seed",
    "checkpoint_freq",
    "env_kwargs",
}
EVALUATE_KEYS = {"policies", "episodes", "seed", "env_kwargs", "no_plots"}
RAY_KEYS = {"cpus_per_trial", "max_retries"}
SPEC_KEYS = {"name", "out", "grid", "train", "evaluate", "ray", "search", "tuned", "_test_fault"}
SEARCH_KEYS = {"space", "num_samples", "seed", "metric"}
DISTRIBUTIONS = {"uniform", "loguniform", "choice", "randint"}
SEARCH_METRICS = {"score", "relative_score"}


class SpecError(ValueError):
    """A sweep file that cannot be run as written."""


class TrialError(RuntimeError):
    """A trial's train.py or evaluate.py exited with an error (Ray retries it)."""


# ---------------------------------------------------------------------------------------------
# the sweep file


def load_spec(path: str | Path) -> dict:
    """Read a sweep file (YAML or JSON) and check its structure."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise SpecError(f"no sweep file {path}")
    spec = yaml.safe_load(path.read_text())
    if not isinstance(spec, dict):
        raise SpecError(f"{path}: a sweep file is a mapping, got {type(spec).__name__}")
    spec.setdefault("name", path.stem)
    check_spec(spec)
    return spec


def _check_keys(where: str, mapping, allowed: set[str], hp_allowed: bool = False) -> None:
    if not isinstance(mapping, dict):
        raise SpecError(f"{where} must be a mapping, got {mapping!r}")
    for key in mapping:
        if key in allowed or (hp_allowed and isinstance(key, str) and key.startswith("hp.")):
            continue
        extra = " or hp.<field>" if hp_allowed else ""
        raise SpecError(f"{where}: unknown key {key!r} (one of {sorted(allowed)}{extra})")


def check_spec(spec: dict) -> None:
    """Structural checks; the values themselves are checked by ``train.py``'s parser in
    :func:`expand_trials`, before any work starts."""
    _check_keys("sweep file", spec, SPEC_KEYS)
    if not re.fullmatch(r"[\w.-]+", str(spec["name"])):
        raise SpecError(f"name must be letters, digits, '_', '-', '.', got {spec['name']!r}")
    grid = spec.get("grid", {})
    _check_keys("grid", grid, TRAIN_KEYS - {"env_kwargs"}, hp_allowed=True)
    for key, values in grid.items():
        if not isinstance(values, list) or not values:
            raise SpecError(f"grid.{key} must be a non-empty list, got {values!r}")
        if len(set(map(json.dumps, values))) != len(values):
            raise SpecError(f"grid.{key} repeats a value: {values!r}")
    train = spec.get("train", {})
    _check_keys("train", train, TRAIN_KEYS | {"hp"}, hp_allowed=True)
    if not isinstance(train.get("hp", {}), dict) or not all(isinstance(v, dict) for v in train.get("hp", {}).values()):
        raise SpecError("train.hp maps an algorithm to its hyperparameters, e.g. {sac: {batch_size: 64}}")
    overlap = set(grid) & set(train)
    if overlap:
        raise SpecError(f"{sorted(overlap)} both in grid and train")
    _check_keys("evaluate", spec.get("evaluate", {}), EVALUATE_KEYS)
    _check_keys("ray", spec.get("ray", {}), RAY_KEYS)
    ray_opts = spec.get("ray", {})
    if not (isinstance(ray_opts.get("cpus_per_trial", 1), int) and ray_opts.get("cpus_per_trial", 1) >= 1):
        raise SpecError("ray.cpus_per_trial must be an integer >= 1")
    if not (isinstance(ray_opts.get("max_retries", 3), int) and ray_opts.get("max_retries", 3) >= 0):
        raise SpecError("ray.max_retries must be an integer >= 0")
    if "search" in spec:
        search = spec["search"]
        _check_keys("search", search, SEARCH_KEYS)
        space = search.get("space")
        if not isinstance(space, dict) or not space:
            raise SpecError("search.space must map parameters to distributions, e.g. alpha: {uniform: [0.05, 0.5]}")
        _check_keys("search.space", space, {"alpha"}, hp_allowed=True)
        for key, dist in space.items():
            if not (isinstance(dist, dict) and len(dist) == 1 and next(iter(dist)) in DISTRIBUTIONS):
                raise SpecError(f"search.space.{key}: one of {sorted(DISTRIBUTIONS)} with its arguments, got {dist!r}")
        if set(space) & (set(grid) | set(train)):
            raise SpecError(f"search.space keys {sorted(set(space) & (set(grid) | set(train)))} also fixed elsewhere")
        if search.get("metric", "score") not in SEARCH_METRICS:
            raise SpecError(f"search.metric must be one of {sorted(SEARCH_METRICS)}")
        if "tuned" in spec:
            raise SpecError("a search file cannot also take tuned configs")


# ---------------------------------------------------------------------------------------------
# trials


def _format_value(value) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, (list, tuple)):
        return "x".join(map(str, value))
    return str(value)


def trial_name(params: dict) -> str:
    """A trial's directory name from its grid values, in the grid's key order: the value of
    ``algo`` and ``env``, ``residual``/``plain``, ``s<seed>``, else ``<key><value>``.
    For example ``RiserVessel3D-v1_sac_residual_s0``."""
    parts = []
    for key, value in params.items():
        if key in ("algo", "env"):
            parts.append(str(value))
        elif key == "residual":
            parts.append("residual" if value else "plain")
        elif key == "seed":
            parts.append(f"s{value}")
        else:
            parts.append(f"{key.removeprefix('hp.')}{_format_value(value)}")
    name = re.sub(r"[^\w.+-]", "-", "_".join(parts)) or "trial"
    return name


def _resolve_train(spec: dict, params: dict, tuned: dict | None = None) -> tuple[dict, dict]:
    """``(train settings, hyperparameter overrides)`` of one trial."""
    train = {k: v for k, v in spec.get("train", {}).items() if k != "hp" and not k.startswith("hp.")}
    train.update({k: v for k, v in params.items() if not k.startswith("hp.")})
    train.setdefault("algo", "sac")
    train.setdefault("env", "RiserVessel3D-v1")
    train.setdefault("residual", True)
    hp = dict(spec.get("train", {}).get("hp", {}).get(train["algo"], {}))
    hp.update({k[3:]: v for k, v in spec.get("train", {}).items() if k.startswith("hp.")})
    hp.update({k[3:]: v for k, v in params.items() if k.startswith("hp.")})
    if tuned:
        train.update({k: v for k, v in tuned.items() if k != "hp"})
        hp.update(tuned.get("hp", {}))
    return train, hp


def _tuned_for(spec: dict, train: dict, tuned_entries: list[dict]) -> dict | None:
    if not train.get("residual", True):
        return None
    matches = [e for e in tuned_entries if all(train.get(k) == v for k, v in e["params"].items())]
    if len(matches) > 1:
        raise SpecError(f"tuned: {len(matches)} configs match the trial {train}")
    return {k: v for k, v in matches[0].items() if k in ("alpha", "hp")} if matches else None


def _read_tuned(spec: dict) -> list[dict]:
    """The best configs of a search (``tuned:``, a path relative to the current directory)."""
    if "tuned" not in spec:
        return []
    path = Path(spec["tuned"]).resolve()
    if not path.is_file():
        raise SpecError(f"tuned: no file {path} (write it with `python sweep.py <search file>`)")
    return json.loads(path.read_text())["best"]


def train_argv(train: dict, hp: dict, out: Path) -> list[str]:
    """The ``train.py`` command line of a trial (without the interpreter and script)."""
    argv = []
    for key, value in train.items():
        flag = "--" + key.replace("_", "-")
        if isinstance(value, bool):
            argv.append(flag if value else f"--no-{key.replace('_', '-')}")
        elif key == "env_kwargs":
            argv += [flag, json.dumps(value, sort_keys=True)]
        else:
            argv += [flag, str(value)]
    if hp:
        argv.append("--hp")
        argv += [f"{k}={','.join(map(str, v)) if isinstance(v, (list, tuple)) else v}" for k, v in hp.items()]
    return [*argv, "--out", str(out), "--no-progress"]


def evaluate_argv(trial: dict) -> list[str]:
    ev = trial["evaluate"]
    argv = [
        "--env",
        trial["train"]["env"],
        "--policies",
        *ev["policies"],
        trial["dir"],
        "--episodes",
        str(ev["episodes"]),
        "--seed",
        str(ev["seed"]),
        "--out",
        str(Path(trial["dir"]) / "eval.partial"),
        "--env-kwargs",
        json.dumps(ev["env_kwargs"], sort_keys=True),
    ]
    return [*argv, "--no-plots"] if ev["no_plots"] else argv


def _validate_train(train: dict, hp: dict, name: str) -> None:
    """Parse the trial's command with ``train.py``'s own parser and checks (no work done)."""
    import contextlib
    import io

    from agents.cli import train as train_script

    stderr = io.StringIO()
    try:
        with contextlib.redirect_stderr(stderr):
            args = train_script.parse_args(train_argv(train, hp, Path("/nonexistent/never")))
            train_script.validate(args)
    except SystemExit:
        message = stderr.getvalue().strip().splitlines()
        raise SpecError(f"trial {name}: {message[-1] if message else 'invalid train settings'}") from None


def make_trial(spec: dict, params: dict, sweep_out: Path, tuned: dict | None = None, name: str | None = None) -> dict:
    """One trial: its name, directory, train settings, hyperparameters and evaluation."""
    train, hp = _resolve_train(spec, params, tuned)
    name = name or trial_name(params)
    ev = {"policies": ["zero", "pd", "sgn", "adaptive"], "episodes": 20, "seed": 20_000, "no_plots": False}
    ev.update(spec.get("evaluate", {}))
    ev.setdefault("env_kwargs", train.get("env_kwargs", {}))  # the agent's own task, for a fair comparison
    fault = set(spec.get("_test_fault", []))
    return {
        "name": name,
        "dir": str(sweep_out / name),
        "params": dict(params),
        "train": train,
        "hp": hp,
        "evaluate": ev,
        "tuned": tuned,
        "test_fault": name in fault,
    }


def sweep_out_dir(spec: dict, out: str | Path | None = None) -> Path:
    return Path(out or spec.get("out") or f"runs/sweeps/{spec['name']}").resolve()


def expand_trials(spec: dict, out: str | Path | None = None, validate: bool = True) -> list[dict]:
    """The grid's trials in a deterministic order (the product of the grid's lists, last key
    fastest), each checked by ``train.py``'s parser before any work."""
    sweep_out = sweep_out_dir(spec, out)
    grid = spec.get("grid", {})
    tuned_entries = _read_tuned(spec)
    trials = []
    for values in itertools.product(*grid.values()):
        params = dict(zip(grid, values, strict=True))
        train, _ = _resolve_train(spec, params)
        trials.append(make_trial(spec, params, sweep_out, _tuned_for(spec, train, tuned_entries)))
    names = [t["name"] for t in trials]
    if len(set(names)) != len(names):
        raise SpecError(f"trial names collide: {sorted(n for n in names if names.count(n) > 1)}")
    unknown = set(spec.get("_test_fault", [])) - set(names)
    if unknown:
        raise SpecError(f"_test_fault names no trial: {sorted(unknown)}")
    if validate:
        for trial in trials:
            _validate_train(trial["train"], trial["hp"], trial["name"])
            if trial["evaluate"]["seed"] < 10_000:
                print(
                    f"sweep: warning: trial {trial['name']} evaluates on seeds from {trial['evaluate']['seed']}, "
                    "which training seeds (< 10000) may reach; use >= 20000 for held-out scores",
                    file=sys.stderr,
                )
    return trials


# ---------------------------------------------------------------------------------------------
# one trial (runs inside a Ray worker)


def is_done(run_dir: Path) -> bool:
    return (run_dir / "eval" / "summary.json").is_file()


def _training_done(run_dir: Path) -> bool:
    return (run_dir / "summary.json").is_file() and (run_dir / "final_model.zip").is_file()


def _attempts(log: Path) -> int:
    if not log.is_file():
        return 0
    return sum(line.startswith(_ATTEMPT) for line in log.read_text(errors="replace").splitlines())


def _run_logged(argv: list[str], log: Path, threads: int, run_dir: Path, fault: bool) -> None:
    """Run ``python <argv>`` through :func:`child_main`, appending stdout and stderr to ``log``."""
    env = dict(os.environ)
    threads_text = str(threads)
    env.update(
        OMP_NUM_THREADS=threads_text, MKL_NUM_THREADS=threads_text, NUMBA_NUM_THREADS=threads_text, PYTHONUNBUFFERED="1"
    )
    env[_PARENT_ENV] = str(os.getpid())
    env.pop(FAULT_ENV, None)
    if fault and not (run_dir / FAULT_MARKER).exists():
        env[FAULT_ENV] = str(run_dir)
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
            f"{argv[0]} exited with {code} (signal {-code})"
            if code < 0
            else f"{argv[0]} exited with {code}; see {log}"
        )


def child_main() -> None:
    """Entry point of a trial's child process: ``python -c ... <script> <args>``.

    Dies with its parent (Linux ``PR_SET_PDEATHSIG``), then runs the script as ``__main__``.
    Under the test-only :data:`FAULT_ENV` it exits hard right after its first checkpoint."""
    import runpy

    if sys.platform.startswith("linux"):
        import ctypes

        ctypes.CDLL(None).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG = 1
        if str(os.getppid()) != os.environ.get(_PARENT_ENV, str(os.getppid())):
            os._exit(1)  # the parent died before prctl took effect
    fault_dir = os.environ.get(FAULT_ENV)
    if fault_dir:
        from agents import checkpoints

        original = checkpoints.write_checkpoint

        def write_then_die(*args, **kwargs):
            written = original(*args, **kwargs)
            Path(fault_dir, FAULT_MARKER).write_text(f"exited after the checkpoint at {written.steps}\n")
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
    (run_dir / "trial.json").write_text(json.dumps(trial, indent=1))
    start = time.perf_counter()
    if not _training_done(run_dir):
        if (run_dir / "config.json").is_file():  # train.py sets aside checkpoints a kill cut short
            argv = ["agents.cli.train", "--resume", str(run_dir), "--no-progress"]
        else:
            argv = ["agents.cli.train", *train_argv(trial["train"], trial["hp"], run_dir)]
        _run_logged(argv, run_dir / "train.log", threads, run_dir, trial.get("test_fault", False))
    partial = run_dir / "eval.partial"
    shutil.rmtree(partial, ignore_errors=True)
    _run_logged(["agents.cli.evaluate", *evaluate_argv(trial)], run_dir / "eval.log", threads, run_dir, False)
    shutil.rmtree(run_dir / "eval", ignore_errors=True)
    partial.replace(run_dir / "eval")  # done, atomically
    return trial_row(trial, ran=True, wall_s=time.perf_counter() - start)


# ---------------------------------------------------------------------------------------------
# the summary table


def trial_row(
    trial: dict, ran: bool | None = None, wall_s: float | None = None, status: str | None = None, error: str = ""
) -> dict:
    """A trial's summary row, read from its files."""
    run_dir = Path(trial["dir"])
    row = {
        "trial": trial["name"],
        "status": status or ("done" if is_done(run_dir) else "pending"),
        **{k: _format_value(v) for k, v in trial["params"].items()},
        "attempts": _attempts(run_dir / "train.log"),
        "timesteps": "",
        "score": math.nan,
        "score_ci95": math.nan,
        "adaptive_score": math.nan,
        "relative_score": math.nan,
        "relative_ci95": math.nan,
        "wall_s": "" if wall_s is None else f"{wall_s:.0f}",
        "error": error,
    }
    if ran is False and row["status"] == "done":
        row["status"] = "done (earlier)"
    summary = run_dir / "summary.json"
    if summary.is_file():
        row["timesteps"] = json.loads(summary.read_text()).get("timesteps", "")
    elif (run_dir / "checkpoints").is_dir():
        from agents.checkpoints import newest_complete

        newest, _ = newest_complete(run_dir / "checkpoints")
        row["timesteps"] = f"{newest.steps} (checkpoint)" if newest is not None else ""
    evaluation = run_dir / "eval" / "summary.json"
    if evaluation.is_file():
        policies = json.loads(evaluation.read_text())["policies"]
        agent = policies[trial["name"]]
        row.update(
            score=agent["score"]["mean"],
            score_ci95=agent["score"]["ci95"],
            adaptive_score=policies[REFERENCE]["score"]["mean"],
            relative_score=agent["relative_score"]["mean"],
            relative_ci95=agent["relative_score"]["ci95"],
        )
    return row


def _num(value: float, digits: int = 4) -> str:
    return "" if not isinstance(value, float) or math.isnan(value) else f"{value:.{digits}g}"


MD_COLUMNS = ["trial", "status", "attempts", "timesteps", "score", "adaptive", "vs adaptive"]


def markdown_row(row: dict) -> str:
    cells = [
        row["trial"],
        row["status"] + (f": {row['error']}" if row["error"] else ""),
        str(row["attempts"]),
        str(row["timesteps"]),
        _num(row["score"]) + (f" ± {_num(row['score_ci95'], 2)}" if _num(row["score_ci95"]) else ""),
        _num(row["adaptive_score"]),
        format_percent(row["relative_score"], row["relative_ci95"]),
    ]
    return "| " + " | ".join(cells) + " |"


def markdown_header() -> str:
    return "| " + " | ".join(MD_COLUMNS) + " |\n|" + "---|" * len(MD_COLUMNS)


def _aggregate(rows: list[dict], grid_keys: list[str]) -> list[str]:
    """Mean over seeds of each other grid point: the score, and the score relative to the
    adaptive law (mean of the per-seed paired ratios), with a 95% CI across seeds."""
    from agents.reporting import summarize

    keys = [k for k in grid_keys if k != "seed"]
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault(tuple(row[k] for k in keys), []).append(row)
    lines = ["| " + " | ".join([*keys, "seeds done", "score", "vs adaptive"]) + " |", "|" + "---|" * (len(keys) + 3)]
    for group, members in groups.items():
        done = [r for r in members if not math.isnan(r["score"])]
        if done:
            score, rel = summarize([r["score"] for r in done]), summarize([r["relative_score"] for r in done])
            score_text = _num(score["mean"]) + (f" ± {_num(score['ci95'], 2)}" if _num(score["ci95"]) else "")
            rel_text = format_percent(rel["mean"], rel["ci95"])
        else:
            score_text = rel_text = ""
        lines.append("| " + " | ".join([*group, f"{len(done)}/{len(members)}", score_text, rel_text]) + " |")
    return lines


def write_summary(rows: list[dict], sweep_out: Path, spec: dict) -> str:
    """Write ``summary.csv`` and ``summary.md`` of the sweep; return the markdown."""
    sweep_out.mkdir(parents=True, exist_ok=True)
    columns = list(dict.fromkeys(k for row in rows for k in row))
    with open(sweep_out / "summary.csv.tmp", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (_num(v, 8) if isinstance(v, float) else v) for k, v in row.items()})
    (sweep_out / "summary.csv.tmp").replace(sweep_out / "summary.csv")
    ev = rows and spec.get("evaluate", {})
    lines = [
        f"# Sweep `{spec['name']}`",
        "",
        f"Score: mean episode cost of the trial's agent (lower is better) on {ev.get('episodes', 20)} held-out "
        f"episodes, seeds from {ev.get('seed', 20000)}, ± 95% CI; vs adaptive: the mean of the per-episode "
        "ratio to the adaptive law's score on the same seeds, minus 1.",
        "",
        markdown_header(),
        *(markdown_row(r) for r in rows),
    ]
    grid_keys = list(spec.get("grid", {}))
    if "seed" in grid_keys and len(spec["grid"]["seed"]) > 1:
        lines += ["", "## Over seeds", "", *_aggregate(rows, grid_keys)]
    text = "\n".join(lines) + "\n"
    (sweep_out / "summary.md.tmp").write_text(text)
    (sweep_out / "summary.md.tmp").replace(sweep_out / "summary.md")
    return text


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


# ---------------------------------------------------------------------------------------------
# Ray Tune


def _tune_space(spec: dict) -> dict:
    from ray import tune

    build = {"uniform": tune.uniform, "loguniform": tune.loguniform, "randint": tune.randint}
    space = {}
    for key, dist in spec["search"]["space"].items():
        ((kind, args),) = dist.items()
        space[key] = tune.choice(args) if kind == "choice" else build[kind](*args)
    for key, values in spec.get("grid", {}).items():
        space[key] = tune.grid_search(values)
    return space


def _search_trial(spec: dict, config: dict, sweep_out: Path) -> dict:
    """A search trial: grid keys first (readable), then a hash of the exact sampled values."""
    params = {k: config[k] for k in spec.get("grid", {})}
    params.update({k: config[k] for k in spec["search"]["space"]})
    digest = hashlib.sha1(json.dumps(params, sort_keys=True).encode()).hexdigest()[:8]
    grid_part = trial_name({k: config[k] for k in spec.get("grid", {})})
    return make_trial(spec, params, sweep_out / "trials", name=f"{grid_part}_{digest}" if grid_part else digest)


def _search_trainable(config: dict, spec: dict, sweep_out: str) -> None:
    from ray import tune

    trial = _search_trial(spec, config, Path(sweep_out))
    row = run_trial(trial, threads=spec.get("ray", {}).get("cpus_per_trial", 1))
    tune.report(
        {
            "score": row["score"],
            "relative_score": row["relative_score"],
            "adaptive_score": row["adaptive_score"],
            "trial": trial["name"],
        }
    )


def run_search(
    spec: dict, out: str | Path | None = None, address: str | None = None, num_cpus: int | None = None, echo=print
) -> dict:
    """Ray Tune search over ``spec['search']['space']`` (random search, seeded), for each point
    of the grid; write ``best_config.json`` (one entry per grid point) and the summary table.

    Each Tune trial is a sweep trial (train, then evaluate on the file's seeds) in
    ``<sweep_out>/trials/<name>``, so a Tune restart (``max_failures``) resumes from its
    checkpoint and a finished trial is not rerun; an interrupted search is restored from
    ``<sweep_out>/tune``."""
    from ray import tune
    from ray.tune.search.basic_variant import BasicVariantGenerator

    sweep_out = sweep_out_dir(spec, out)
    sweep_out.mkdir(parents=True, exist_ok=True)
    search = spec["search"]
    metric = search.get("metric", "score")
    for values in itertools.product(*spec.get("grid", {}).values()):  # every check before any work
        config = dict(zip(spec.get("grid", {}), values, strict=True))
        config.update({k: _first(d) for k, d in search["space"].items()})
        trial = _search_trial(spec, config, sweep_out)
        _validate_train(trial["train"], trial["hp"], trial["name"])
    started = init_ray(address, num_cpus)
    ray_opts = spec.get("ray", {})
    trainable = tune.with_resources(
        tune.with_parameters(_search_trainable, spec=spec, sweep_out=str(sweep_out)),
        {"cpu": ray_opts.get("cpus_per_trial", 1)},
    )
    experiment = sweep_out / "tune" / "search"
    try:
        if tune.Tuner.can_restore(experiment):
            echo(f"search {spec['name']}: restoring {experiment}")
            tuner = tune.Tuner.restore(str(experiment), trainable, resume_errored=True)
        else:
            tuner = tune.Tuner(
                trainable,
                param_space=_tune_space(spec),
                tune_config=tune.TuneConfig(
                    metric=metric,
                    mode="min",
                    num_samples=search.get("num_samples", 4),
                    search_alg=BasicVariantGenerator(random_state=search.get("seed", 0)),
                ),
                run_config=tune.RunConfig(
                    name="search",
                    storage_path=str(sweep_out / "tune"),
                    failure_config=tune.FailureConfig(max_failures=ray_opts.get("max_retries", 3)),
                    verbose=1,
                ),
            )
        results = tuner.fit()
    finally:
        if started:
            import ray

            ray.shutdown()
    rows, best = [], {}
    grid_keys = list(spec.get("grid", {}))
    for result in results:
        trial = _search_trial(spec, result.config, sweep_out)
        error = "" if result.error is None else _error_text(result.error)
        rows.append(trial_row(trial, status="failed" if error else None, error=error))
        value = (result.metrics or {}).get(metric, math.nan)
        if error or not isinstance(value, float) or math.isnan(value):
            continue
        group = tuple(result.config[k] for k in grid_keys)
        # ties (e.g. residual agents still at their zero-initialised start) go to the first trial
        # by name, so that a restored search picks the same best config whatever the result order
        if group not in best or (value, trial["name"]) < (best[group]["score"], best[group]["trial"]):
            best[group] = {
                "params": {k: result.config[k] for k in grid_keys},
                **({"alpha": result.config["alpha"]} if "alpha" in result.config else {}),
                "hp": {k[3:]: result.config[k] for k in search["space"] if k.startswith("hp.")},
                "score": value,
                "metric": metric,
                "trial": trial["name"],
            }
    rows.sort(key=lambda r: r["trial"])
    text = write_summary(rows, sweep_out, spec)
    document = {
        "search": spec["name"],
        "metric": metric,
        "mode": "min",
        "space": search["space"],
        "evaluate": spec.get("evaluate", {}),
        "best": list(best.values()),
    }
    (sweep_out / "best_config.json").write_text(json.dumps(document, indent=1))
    echo(text)
    echo(f"best configs -> {sweep_out / 'best_config.json'} (feed them to a sweep with `tuned: <that path>`)")
    return document


def _first(dist: dict):
    """A representative value of a distribution, for checking the settings before any work."""
    ((kind, args),) = dist.items()
    return args[0] if kind in ("choice", "randint") else float(args[0])
