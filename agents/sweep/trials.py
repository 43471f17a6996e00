"""Trials: the grid's points, their names, commands and directories."""

from __future__ import annotations

import itertools
import json
import re
import sys
from pathlib import Path

from agents.sweep.spec import SpecError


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
    return {
        "name": name,
        "dir": str(sweep_out / name),
        "params": dict(params),
        "train": train,
        "hp": hp,
        "evaluate": ev,
        "tuned": tuned,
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
