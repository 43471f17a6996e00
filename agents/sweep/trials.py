"""Trials: the grid's points, their names, commands and directories."""

from __future__ import annotations

import itertools
import json
import re
import sys
from pathlib import Path

from agents.rundir import PARTIAL_EVALUATION_DIR, TRIAL_RECORD
from agents.sweep.spec import SpecError, check_name
from baselines.registry import DEFAULT_POLICIES
from riser_gym.protocol import REPORTED_SPLIT, TEST_EPISODES, TEST_SEED, evaluation_split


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
    from agents.rundir import RunConfigError, read_json

    if "tuned" not in spec:
        return []
    path = Path(str(spec["tuned"])).resolve()
    if not path.is_file():
        raise SpecError(f"tuned: no file {path} (write it with `python sweep.py <search file>`)")
    try:
        document = read_json(path, "a search's best configs (JSON)")
    except RunConfigError as error:
        raise SpecError(f"tuned: {error}") from None
    best = document.get("best") if isinstance(document, dict) else None
    if not isinstance(best, list) or not all(isinstance(e, dict) and isinstance(e.get("params"), dict) for e in best):
        raise SpecError(f"tuned: {path}: field 'best' must be a list of objects with 'params', as sweep.py writes it")
    return best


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
        str(Path(trial["dir"]) / PARTIAL_EVALUATION_DIR),
        "--env-kwargs",
        json.dumps(ev["env_kwargs"], sort_keys=True),
    ]
    if ev.get("split") is not None:  # else evaluate.py's default: a suite task's test split
        argv += ["--split", ev["split"]]
    return [*argv, "--no-plots"] if ev["no_plots"] else argv


_NOWHERE = Path("/nonexistent/never")
#: Entries of a run's config.json that do not describe what it trains (where it is, how it was
#: started and with what packages): not compared with a trial's settings.
_INCIDENTAL = ("out", "progress_bar", "versions", "command")


def _validate_train(train: dict, hp: dict, name: str) -> dict:
    """The run config the trial's ``train.py`` command would write (without its directory),
    checked as ``train.py`` checks it (:meth:`agents.run.RunConfig.check`; no work done)."""
    from agents.run import RunConfig

    settings = {key: value for key, value in train.items() if key not in ("force", "resume", "no_progress")}
    try:
        config = RunConfig.from_settings({**settings, "out": str(_NOWHERE), "progress_bar": False}, hp)
        config.check()
    except ValueError as error:
        raise SpecError(f"trial {name}: {error}") from None
    return config.to_dict()


def _validate_evaluate(trial: dict) -> None:
    """The trial's ``evaluate:`` settings, checked as ``evaluate.py`` checks them (before Ray)."""
    from agents.cli.evaluate import MAX_EPISODES, MAX_SEED
    from agents.factory import POLICY_NAMES, check_task_kwargs

    name, ev = trial["name"], trial["evaluate"]
    policies = ev["policies"]
    if not isinstance(policies, list) or not all(isinstance(p, str) for p in policies):
        raise SpecError(f"trial {name}: evaluate.policies must be a list of policy names, got {policies!r}")
    for policy in policies:
        if policy not in POLICY_NAMES and not Path(policy).exists():
            raise SpecError(
                f"trial {name}: evaluate.policies: {policy!r} is neither a baseline "
                f"({', '.join(sorted(POLICY_NAMES))}) nor an existing run"
            )
        if policy not in POLICY_NAMES and Path(policy).name == name:  # its label would collide with the trial's
            raise SpecError(f"trial {name}: evaluate.policies: {policy!r} has the trial's own name")
    episodes, seed = ev["episodes"], ev["seed"]
    if not (isinstance(episodes, int) and not isinstance(episodes, bool) and 2 <= episodes <= MAX_EPISODES):
        raise SpecError(f"trial {name}: evaluate.episodes must be an integer in [2, {MAX_EPISODES}], got {episodes!r}")
    if not (isinstance(seed, int) and not isinstance(seed, bool) and 0 <= seed <= MAX_SEED - episodes + 1):
        raise SpecError(
            f"trial {name}: evaluate.seed must be an integer in [0, {MAX_SEED - episodes + 1}], got {seed!r}"
        )
    try:
        split = evaluation_split(trial["train"]["env"], ev.get("split"))
    except ValueError as error:
        raise SpecError(f"trial {name}: evaluate.split: {error}") from None
    # a sweep on validation seeds selects its model: never on held-out conditions
    if split == REPORTED_SPLIT and seed < TEST_SEED:
        raise SpecError(
            f"trial {name}: evaluate.seed {seed} is not a test seed ({TEST_SEED}+), and selection runs on the "
            f"training split: set evaluate.split: train (the {REPORTED_SPLIT} split is held out with the test seeds)"
        )
    if "split" in ev["env_kwargs"]:
        raise SpecError(f"trial {name}: evaluate.env_kwargs: the split is evaluate.split's, got {ev['env_kwargs']}")
    if not isinstance(ev["no_plots"], bool):
        raise SpecError(f"trial {name}: evaluate.no_plots must be true or false, got {ev['no_plots']!r}")
    try:
        check_task_kwargs(trial["train"]["env"], ev["env_kwargs"])
    except ValueError as error:
        raise SpecError(f"trial {name}: evaluate.env_kwargs: {error}") from None


def _plain(value):
    """``value`` as JSON would give it back (tuples as lists), for comparing with a file."""
    return json.loads(json.dumps(value, sort_keys=True))


def _differences(here: dict, recorded: dict, prefix: str = "") -> list[str]:
    """The settings where ``here`` (the sweep file's) and ``recorded`` (a trial's files) differ."""
    found = []
    for key in sorted(set(here) | set(recorded), key=str):
        mine, theirs = here.get(key, "<absent>"), recorded.get(key, "<absent>")
        if isinstance(mine, dict) and isinstance(theirs, dict):
            found += _differences(mine, theirs, f"{prefix}{key}.")
        elif mine != theirs:
            found.append(f"{prefix}{key} {json.dumps(mine)} here, {json.dumps(theirs)} recorded")
    return found


#: The parts of a trial that its ``trial.json`` records and a rerun must match.
TRIAL_SETTINGS = ("params", "train", "hp", "evaluate", "tuned")


def check_existing(trial: dict, config: dict) -> None:
    """A trial directory that already holds files is reused only if they record this trial's
    settings: its ``trial.json`` the same settings (:data:`TRIAL_SETTINGS`), its ``config.json``
    (a train.py run there, the sweep's or not) the run config this trial's command writes
    (``config``); otherwise a :class:`SpecError` naming the trial and the settings that differ."""
    from agents.run import RunConfig
    from agents.rundir import CONFIG, RunConfigError, read_json

    run_dir, name = Path(trial["dir"]), trial["name"]
    record = run_dir / TRIAL_RECORD
    if record.is_file():
        try:
            recorded = read_json(record, "a trial's record (JSON)")
        except RunConfigError as error:
            raise SpecError(f"trial {name}: {error}") from None
        if not isinstance(recorded, dict) or not all(
            isinstance(recorded.get(k, {}), (dict, type(None))) for k in TRIAL_SETTINGS
        ):
            raise SpecError(
                f"trial {name}: {record} is not a trial's record (an object of {', '.join(TRIAL_SETTINGS)})"
            )
        here = _plain({k: trial[k] for k in TRIAL_SETTINGS})
        differ = _differences(here, {k: recorded.get(k, "<absent>") for k in TRIAL_SETTINGS})
        if differ:
            raise SpecError(
                f"trial {name}: {run_dir} holds a trial of other settings ({'; '.join(differ[:3])}"
                f"{'; ...' if len(differ) > 3 else ''}): use another out, or delete that trial's directory"
            )
    if (run_dir / CONFIG).is_file():
        try:
            recorded = RunConfig.load(run_dir).to_dict()  # an older run's file migrated
        except RunConfigError as error:
            raise SpecError(f"trial {name}: {error}") from None
        here = _plain({k: v for k, v in config.items() if k not in _INCIDENTAL})
        theirs = {k: recorded[k] for k in here if k in recorded}
        here = {k: v for k, v in here.items() if k in theirs}
        differ = _differences(here, _plain(theirs))
        if differ:
            raise SpecError(
                f"trial {name}: {run_dir / CONFIG} is a run of other settings than the trial's "
                f"({'; '.join(differ[:3])}{'; ...' if len(differ) > 3 else ''}): use another out, or move that run away"
            )


def make_trial(spec: dict, params: dict, sweep_out: Path, tuned: dict | None = None, name: str | None = None) -> dict:
    """One trial: its name, directory, train settings, hyperparameters and evaluation."""
    train, hp = _resolve_train(spec, params, tuned)
    name = check_name("trial name", name or trial_name(params))
    ev = {"policies": list(DEFAULT_POLICIES), "episodes": TEST_EPISODES, "seed": TEST_SEED, "no_plots": False}
    ev.update(spec.get("evaluate", {}))
    # the agent's own task, for a fair comparison, on the split evaluate.py scores (evaluate.split)
    ev.setdefault("env_kwargs", {k: v for k, v in train.get("env_kwargs", {}).items() if k != "split"})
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
    fastest), each checked as ``train.py`` checks a run (:meth:`agents.run.RunConfig.check`)
    before any work."""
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
            config = _validate_train(trial["train"], trial["hp"], trial["name"])
            _validate_evaluate(trial)
            check_existing(trial, config)
            if trial["evaluate"]["seed"] < TEST_SEED:
                print(
                    f"sweep: warning: trial {trial['name']} evaluates on seeds from {trial['evaluate']['seed']}, "
                    f"below the held-out test seeds (>= {TEST_SEED}, riser_gym.protocol); training or model "
                    "selection may have seen them",
                    file=sys.stderr,
                )
    return trials
