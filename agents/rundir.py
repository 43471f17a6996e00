"""A ``train.py`` run directory: the names of its files (written once, here), the marker that
says a run of this project wrote it, its ``config.json``'s schema, and the two clean-ups that
may delete anything (``--force`` and stale temporary files); :class:`RunDir`, a run directory as
an object (its files, whether it holds a finished run, the ``--force`` clean-up, its best policy).

A run writes :data:`MARKER` before any other file. ``--force`` deletes only the run's own files
(:data:`RUN_FILES`, :data:`RUN_DIRS`, the lock, temporary files of dead processes, and what a
sweep writes beside a trial's run, :data:`SWEEP_FILES`); a directory that holds anything else is
refused, naming what it holds, so that a mistyped ``--out`` never deletes data that is not a
run. A directory written before the marker existed is recognised by a ``config.json`` that
passes :func:`check_run_config`.
"""

from __future__ import annotations

import json
import os
import re
import shutil
from numbers import Integral, Real
from pathlib import Path

__all__ = [
    "CONFIG",
    "MARKER",
    "RUN_DIRS",
    "RUN_FILES",
    "RunConfigError",
    "RunDir",
    "RunExists",
    "check_run_config",
    "clear_run",
    "foreign_entries",
    "is_run_directory",
    "read_json",
    "read_run_config",
    "remove_stale_temporaries",
    "write_marker",
]

#: Written first by every run: this directory is a run of this project (``--force`` may clear it).
MARKER = ".riser-gym-run"
CONFIG = "config.json"
EVALUATIONS = "evaluations.json"
SUMMARY = "summary.json"
BEST_MODEL = "best_model.zip"
FINAL_MODEL = "final_model.zip"
BEST_NORMALIZER = "best_vecnormalize.pkl"
FINAL_NORMALIZER = "vecnormalize.pkl"
CHECKPOINTS = "checkpoints"
TENSORBOARD = "tb"
#: What a run writes (besides :data:`MARKER` and the lock); ``--force`` deletes these, so that a
#: new run never inherits an old run's evaluations, best model or checkpoints.
RUN_FILES = (CONFIG, EVALUATIONS, SUMMARY, BEST_MODEL, FINAL_MODEL, BEST_NORMALIZER, FINAL_NORMALIZER)
RUN_DIRS = (CHECKPOINTS, TENSORBOARD)
#: The parts every checkpoint of a run has (an off-policy agent's adds its replay buffer):
#: written by :class:`agents.callbacks.RunCallback`, required by ``--resume``.
CHECKPOINT_MODEL, CHECKPOINT_ENV, CHECKPOINT_RANDOM, CHECKPOINT_EVALUATIONS = (
    "model.zip",
    "env.pkl",
    "random.pkl",
    EVALUATIONS,
)
CHECKPOINT_PARTS = (CHECKPOINT_MODEL, CHECKPOINT_ENV, CHECKPOINT_RANDOM, CHECKPOINT_EVALUATIONS)
CHECKPOINT_REPLAY_BUFFER = "replay_buffer.pkl"
#: What a sweep writes into a trial's directory beside the run (:mod:`agents.sweep`).
TRIAL_RECORD, TRAIN_LOG, EVALUATION_LOG = "trial.json", "train.log", "eval.log"
#: A trial's evaluation (evaluate.py's outputs), written into the partial one and renamed.
EVALUATION_DIR, PARTIAL_EVALUATION_DIR = "eval", "eval.partial"
SWEEP_FILES = (TRIAL_RECORD, TRAIN_LOG, EVALUATION_LOG)
SWEEP_DIRS = (EVALUATION_DIR, PARTIAL_EVALUATION_DIR)
#: ``<dir>/.tmp-<pid>-<name>``: an atomic write in progress (:func:`agents.checkpoints.atomic_write`).
TEMPORARY = re.compile(r"\.tmp-(\d+)-.+")
#: Checkpoint files of an earlier train.py (SB3's ``CheckpointCallback``), refused by ``--resume``.
OLD_CHECKPOINT = re.compile(r"rl_model_(vecnormalize_)?\d+_steps\.(zip|pkl)")


class RunConfigError(ValueError):
    """A run's ``config.json`` that cannot be read as one."""


# ---------------------------------------------------------------------------------------------
# config.json

_NUMBER = "a number"
_INTEGER = "an integer"
_BOOL = "true or false"
_STRING = "a string"
_OBJECT = "an object"

#: ``field: what it must be`` of every config.json; the optional fields were added over time
#: (older runs lack them: :meth:`agents.run.RunConfig.from_dict` gives them the values those runs had).
REQUIRED_FIELDS = {
    "algo": _STRING,
    "env": _STRING,
    "residual": _BOOL,
    "alpha": _NUMBER,
    "history": _INTEGER,
    "normalize": _BOOL,
    "timesteps": _INTEGER,
    "seed": _INTEGER,
    "n_envs": _INTEGER,
    "eval_freq": _INTEGER,
    "eval_episodes": _INTEGER,
    "eval_seed": _INTEGER,
    "checkpoint_freq": _INTEGER,
    "hyperparameters": _OBJECT,
    "env_kwargs": _OBJECT,
}
OPTIONAL_FIELDS = {
    "previous_action": _BOOL,
    "normalize_reward": _BOOL,
    "rate_penalty": _NUMBER,
    "action_repeat": _INTEGER,
    "action_ramp": _BOOL,
    "action_scale": _NUMBER,
    "zero_init": _BOOL,
    "critic_warmup": _INTEGER,
    "evaluate_start": _BOOL,
    "smoothing": _NUMBER,
    "base": _STRING,
    "out": _STRING,
    "progress_bar": _BOOL,
    "versions": _OBJECT,
    "command": _STRING,
}


def _is(value, kind: str) -> bool:
    if kind == _BOOL:
        return isinstance(value, bool)
    if kind == _INTEGER:
        return isinstance(value, Integral) and not isinstance(value, bool)
    if kind == _NUMBER:
        return isinstance(value, Real) and not isinstance(value, bool)
    if kind == _STRING:
        return isinstance(value, str)
    return isinstance(value, dict)


def read_json(path: str | Path, what: str = "a JSON document"):
    """The JSON document in ``path``; :class:`RunConfigError` naming the file if it is not one."""
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
        return json.loads(text)
    except UnicodeDecodeError:
        raise RunConfigError(f"{path}: not {what} (not UTF-8 text)") from None
    except json.JSONDecodeError as error:
        raise RunConfigError(f"{path}: not {what} ({error})") from None


def check_run_config(config, path: str | Path = CONFIG) -> dict:
    """``config`` if it has every field of a run's config with the right type; else a
    :class:`RunConfigError` naming the file, the field and what it must be."""
    if not isinstance(config, dict):
        raise RunConfigError(f"{path}: a run's config is a JSON object, got {type(config).__name__}")
    for name, kind in REQUIRED_FIELDS.items():
        if name not in config:
            raise RunConfigError(f"{path}: field {name!r} is missing (it must be {kind})")
    for name, kind in {**REQUIRED_FIELDS, **OPTIONAL_FIELDS}.items():
        if name in config and not _is(config[name], kind):
            raise RunConfigError(f"{path}: field {name!r} must be {kind}, got {config[name]!r}")
    if config.get("recipe") is not None and not isinstance(config["recipe"], str):
        raise RunConfigError(f"{path}: field 'recipe' must be a string or null, got {config['recipe']!r}")
    return config


def read_run_config(run_dir: str | Path) -> dict:
    """The checked ``config.json`` of the run in ``run_dir`` (:func:`check_run_config`)."""
    path = Path(run_dir) / CONFIG
    if not path.is_file():
        raise RunConfigError(f"{run_dir} is not a training run directory (no {CONFIG})")
    return check_run_config(read_json(path, "a run's config (JSON)"), path)


def is_run_directory(run_dir: str | Path) -> bool:
    """``run_dir`` was written by a run of this project: it has the marker, or (a run from
    before the marker) a ``config.json`` that reads as a run's config."""
    run_dir = Path(run_dir)
    if (run_dir / MARKER).is_file():
        return True
    try:
        read_run_config(run_dir)
    except (RunConfigError, OSError):
        return False
    return True


def write_marker(run_dir: str | Path) -> None:
    """Mark ``run_dir`` as a run of this project (before the run writes anything else)."""
    from agents.checkpoints import atomic_write_text

    path = Path(run_dir) / MARKER
    if not path.is_file():
        atomic_write_text(path, "a run directory of riser-gym's train.py; --force deletes only its run files\n")


# ---------------------------------------------------------------------------------------------
# clean-ups


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return pid > 0
    return pid > 0


def remove_stale_temporaries(folder: str | Path) -> list[Path]:
    """Delete the ``.tmp-<pid>-*`` files and directories that dead processes left in ``folder``
    (an atomic write or a checkpoint cut short by a kill); those of live processes stay."""
    removed = []
    folder = Path(folder)
    if not folder.is_dir():
        return removed
    for path in folder.iterdir():
        match = TEMPORARY.fullmatch(path.name)
        if match is None or _pid_alive(int(match.group(1))):
            continue
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path, ignore_errors=True)
        else:
            path.unlink(missing_ok=True)
        removed.append(path)
    return removed


def _own(name: str) -> bool:
    from agents.checkpoints import LOCK

    return (
        name in RUN_FILES
        or name in RUN_DIRS
        or name in SWEEP_FILES
        or name in SWEEP_DIRS
        or name in (MARKER, LOCK)
        or TEMPORARY.fullmatch(name) is not None
    )


def _checkpoints_foreign(folder: Path) -> list[Path]:
    """Entries of ``checkpoints/`` that no run wrote: anything but checkpoint directories (also
    those set aside in ``broken/``), temporary ones and an earlier train.py's checkpoint files."""
    from agents.checkpoints import CHECKPOINT_PREFIX

    foreign = []
    for path in folder.iterdir():
        name = path.name
        if name == "broken" and path.is_dir() and not path.is_symlink():
            foreign += _checkpoints_foreign(path)
        elif name.startswith(CHECKPOINT_PREFIX) and name[len(CHECKPOINT_PREFIX) :].isdigit() and path.is_dir():
            continue
        elif TEMPORARY.fullmatch(name) or OLD_CHECKPOINT.fullmatch(name):
            continue
        else:
            foreign.append(path)
    return foreign


def _tensorboard_foreign(folder: Path) -> list[Path]:
    """Entries of ``tb/`` that SB3 did not write (it writes ``run_<k>/events.out.tfevents.*``)."""
    foreign = []
    for path in folder.iterdir():
        if not (re.fullmatch(r"run_\d+", path.name) and path.is_dir() and not path.is_symlink()):
            foreign.append(path)
            continue
        foreign += [event for event in path.iterdir() if not event.name.startswith("events.out.tfevents.")]
    return foreign


def foreign_entries(run_dir: str | Path) -> list[Path]:
    """What in ``run_dir`` a run of this project did not write (``--force`` refuses to delete
    it): entries of other names, and in ``checkpoints/`` anything but checkpoints."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        return []
    foreign = [path for path in sorted(run_dir.iterdir()) if not _own(path.name)]
    for name in RUN_FILES:
        if (run_dir / name).is_dir():
            foreign.append(run_dir / name)
    for name in RUN_DIRS:
        if (run_dir / name).exists() and not (run_dir / name).is_dir():
            foreign.append(run_dir / name)
    if (run_dir / CHECKPOINTS).is_dir():
        foreign += _checkpoints_foreign(run_dir / CHECKPOINTS)
    if (run_dir / TENSORBOARD).is_dir():
        foreign += _tensorboard_foreign(run_dir / TENSORBOARD)
    return foreign


def clear_run(run_dir: str | Path) -> None:
    """Delete a previous run's files from ``run_dir`` (only :data:`RUN_FILES`, :data:`RUN_DIRS`
    and temporary files of dead processes). The caller has checked :func:`foreign_entries`."""
    run_dir = Path(run_dir)
    for name in RUN_FILES:
        (run_dir / name).unlink(missing_ok=True)
    for name in RUN_DIRS:
        if (run_dir / name).is_dir():
            shutil.rmtree(run_dir / name)
    remove_stale_temporaries(run_dir)


# ---------------------------------------------------------------------------------------------
# the run directory as an object


class RunExists(RuntimeError):
    """The run directory holds a run that this command may not overwrite or resume."""


class RunDir:
    """A run directory: its files' paths, whether it holds a (finished) run, the ``--force``
    clean-up of its own files only, and its best policy."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)

    def __truediv__(self, name: str) -> Path:
        return self.path / name

    def __str__(self) -> str:
        return str(self.path)

    @property
    def config_path(self) -> Path:
        return self.path / CONFIG

    def holds_run(self) -> bool:
        """A run started here (its ``config.json`` is written first, after the marker)."""
        return self.config_path.exists()

    def is_finished(self, timesteps: int, n_envs: int) -> bool:
        """The run trained its whole budget: ``summary.json`` (written last) says so."""
        try:
            summary = json.loads((self.path / SUMMARY).read_text())
        except (OSError, ValueError):
            return False
        steps = summary.get("timesteps") if isinstance(summary, dict) else None
        if not isinstance(steps, int) or isinstance(steps, bool):
            return False  # a damaged summary: the run is resumed from its checkpoints
        return (self.path / FINAL_MODEL).is_file() and steps >= timesteps - (n_envs - 1)

    def check_force(self) -> None:
        """``--force`` may clear this directory: it holds nothing but a run's files, and any
        ``config.json`` in it is a run's (or the run's marker is there); else :class:`RunExists`
        naming what is in the way (nothing is deleted)."""
        if not self.path.is_dir():
            return
        foreign = foreign_entries(self.path)
        if foreign:
            more = f" (and {len(foreign) - 1} more)" if len(foreign) > 1 else ""
            raise RunExists(
                f"--force: {self.path} holds {foreign[0]}{more}, which no run of this project wrote: refusing to "
                "delete it (choose another --out, or move it away)"
            )
        if self.config_path.exists() and not is_run_directory(self.path):
            try:
                read_run_config(self.path)
                why = ""
            except (ValueError, OSError) as error:
                why = f" ({error})"
            raise RunExists(
                f"--force: {self.config_path} is not the config of a riser-gym run{why}: refusing to delete it"
            )

    def clear(self) -> None:
        """Delete a previous run's files (:func:`clear_run`), after :meth:`check_force`."""
        self.check_force()
        clear_run(self.path)

    def best_policy(self, model: str | Path | None = None) -> tuple[Path, Path | None]:
        """``(model zip, normaliser or None)``: the run's best model if it kept one, else its
        final model (or the zip ``model`` inside the run), with the normaliser saved beside it;
        a ``ValueError`` if the run has no model yet or lacks a normaliser it needs."""
        if model is None:
            model_path = next((self.path / f for f in (BEST_MODEL, FINAL_MODEL) if (self.path / f).is_file()), None)
            if model_path is None:
                raise ValueError(f"{self.path} has no best_model.zip or final_model.zip yet")
        else:
            model_path = Path(model)
        stem = model_path.name.removesuffix(".zip")
        candidates = {
            BEST_MODEL.removesuffix(".zip"): BEST_NORMALIZER,
            FINAL_MODEL.removesuffix(".zip"): FINAL_NORMALIZER,
        }
        stats = self.path / candidates.get(stem, f"{stem}_vecnormalize.pkl")
        config = read_run_config(self.path)
        if config.get("normalize", False) and not stats.is_file():
            raise ValueError(
                f"{model_path} was trained on normalised observations: its statistics {stats.name} must "
                f"be beside it in {self.path}"
            )
        return model_path, stats if stats.is_file() else None
