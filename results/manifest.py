"""The results manifest, ``results/experiments.yaml``, read once into frozen dataclasses.

Every committed model lives in ``results/models/<env>_<id>_s<seed>/``: ``<env>`` the task it was
trained on, ``<id>`` its experiment family's key in the manifest. The evaluation, the tables and
the learning curves find a model's family, label and status here, so a run's name is never
parsed or relabelled anywhere else; the trainer (:mod:`results.train`) finds how a family is
trained (its :class:`Recipe`: a trainer of the manifest filled with the family's fields).
"""

from __future__ import annotations

import re
import shlex
import string
from dataclasses import dataclass, field
from pathlib import Path

from riser_gym.protocol import TEST_EPISODES, TEST_SEED

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
MODELS = RESULTS / "models"
MANIFEST = RESULTS / "experiments.yaml"
STATUSES = ("current", "ablation", "legacy")
CURVES = (None, "validation", "apg")

_RUN_NAME = re.compile(r"^(?P<env>\w+-v\d+)_(?P<id>.+)_s(?P<seed>\d+)$")


@dataclass(frozen=True)
class Program:
    """A program a trainer runs: its command, the file whose presence marks a run directory that
    exists, how such a run goes on (``None``: the marker is written when the run ends, so a run
    that wrote it is finished and kept; until then the program's own command continues it from
    its checkpoints), and the files of a run that make a model (``optional``:
    copied where the run wrote them)."""

    command: tuple[str, ...]
    marker: str
    resume: tuple[str, ...] | None
    model_files: tuple[str, ...]
    optional_files: tuple[str, ...] = ()


#: The programs of ``trainers:`` (``program:``), by name.
PROGRAMS = {
    "train.py": Program(
        command=("python", "train.py"),
        marker="config.json",
        resume=("python", "train.py", "--resume", "{run}", "--no-progress"),
        model_files=("config.json", "best_model.zip", "evaluations.json", "summary.json"),
        optional_files=("best_vecnormalize.pkl",),  # --normalize runs
    ),
    "agents.apg": Program(
        command=("python", "-m", "agents.apg"),
        marker="apg.pt",  # written when the run ends
        resume=None,
        model_files=("apg.pt", "apg.json", "curve.json"),
    ),
}


@dataclass(frozen=True)
class Recipe:
    """How a family is trained on one env: a program's arguments and its run directory (from the
    repository root), both with ``{env}`` and ``{seed}`` to fill."""

    program: str
    args: tuple[str, ...]
    run: str

    def command(self, env_id: str, seed: int) -> list[str]:
        """The command that trains ``seed`` from scratch."""
        return [*PROGRAMS[self.program].command, *(a.format(env=env_id, seed=seed) for a in self.args)]

    def run_dir(self, env_id: str, seed: int) -> str:
        return self.run.format(env=env_id, seed=seed)

    @property
    def template(self) -> str:
        """The command with ``{env}`` and ``{seed}`` unfilled, as benchmark.md prints it."""
        return " ".join((*PROGRAMS[self.program].command, *self.args))


def task_name(env_id: str) -> str:
    """The task of an env id without its version: ``RiserVessel3D-v0`` -> ``RiserVessel3D``."""
    return env_id.rsplit("-v", 1)[0]


@dataclass(frozen=True)
class Experiment:
    """One experiment family: its models on each env it was trained on, one per training seed."""

    id: str
    label: str
    method: str
    envs: dict[str, tuple[int, ...]]
    status: dict[str, str]
    #: Per env: the command that trained a seed (the recipe's, or the recorded ``history:``).
    train: dict[str, str]
    curves: str | None = None
    study: str | None = None
    #: Per env with a trainer: the recipe :mod:`results.train` runs (none for a ``history:``).
    recipes: dict[str, Recipe] = field(default_factory=dict)

    def run_name(self, env_id: str, seed: int) -> str:
        return f"{env_id}_{self.id}_s{seed}"

    def model_dirs(self, env_id: str) -> list[Path]:
        """The model directories trained on ``env_id``, in seed order."""
        return [MODELS / self.run_name(env_id, seed) for seed in self.envs[env_id]]

    def env_for(self, task: str) -> str | None:
        """The env id this family was trained on for the evaluated ``task`` id (any version)."""
        return next((e for e in self.envs if task_name(e) == task_name(task)), None)


@dataclass(frozen=True)
class Manifest:
    """The evaluation protocol, the baselines and the experiment families, in table order."""

    tasks: dict[str, str]
    episodes: int
    seed: int
    reference: str
    trace: tuple[str, ...]
    baselines: dict[str, bool]
    experiments: dict[str, Experiment] = field(default_factory=dict)
    #: The task suite's trained families (``suite:``; scored by :mod:`results.suite`).
    suite: dict[str, Experiment] = field(default_factory=dict)

    @property
    def families(self) -> dict[str, Experiment]:
        """Every experiment family, the base tasks' and the suite's."""
        return {**self.experiments, **self.suite}

    def alias(self, task: str) -> str:
        """``nominal`` / ``random``: a task's short name (the quotes in the READMEs use it)."""
        return next(a for a, t in self.tasks.items() if t == task)

    def locate(self, run_name: str) -> tuple[Experiment, str, int]:
        """The family, training env and seed of a model directory's name (``KeyError`` if the
        name is no family's)."""
        match = _RUN_NAME.match(run_name)
        families = self.families
        if not match or match["id"] not in families:
            raise KeyError(f"{run_name!r} is no model of results/experiments.yaml")
        experiment = families[match["id"]]
        env_id, seed = match["env"], int(match["seed"])
        if seed not in experiment.envs.get(env_id, ()):
            raise KeyError(f"{run_name!r}: experiments.yaml lists no seed {seed} on {env_id} for {experiment.id}")
        return experiment, env_id, seed

    def model_dirs(self, task: str) -> list[str]:
        """Every model evaluated on ``task`` (trained on any version of it), as ``evaluate.py``
        takes them (paths from the repository root), sorted by name."""
        dirs = []
        for experiment in self.experiments.values():
            env_id = experiment.env_for(task)
            if env_id is not None:
                dirs += experiment.model_dirs(env_id)
        return [str(d.relative_to(ROOT)) for d in sorted(dirs, key=lambda d: d.name)]

    def trace_policies(self, task: str) -> list[str]:
        """``evaluate.py --trace``'s arguments on ``task``: baseline names and model directories."""
        out = []
        for name in self.trace:
            if name in self.baselines:
                out.append(name)
                continue
            stem, seed = name.rsplit("_s", 1)
            env_id = self.experiments[stem].env_for(task)
            if env_id is not None:
                out.append(str((MODELS / f"{env_id}_{stem}_s{seed}").relative_to(ROOT)))
        return out


def _per_env(value, envs, what: str, key: str) -> dict[str, str]:
    if isinstance(value, dict):
        if set(value) != set(envs):
            raise ValueError(f"experiments.yaml: {key}: {what} names {sorted(value)}, its envs are {sorted(envs)}")
        return dict(value)
    return {env: value for env in envs}


_RECIPE_KEYS = ("trainer", "run")  # a train: entry's keys that are not its trainer's fields


def _fields(template: str) -> set[str]:
    return {name for _, name, _, _ in string.Formatter().parse(template) if name}


def _trainers(data: dict) -> dict[str, dict]:
    """The ``trainers:`` section, checked: a known program, defaults that are fields of its args."""
    trainers = data.get("trainers") or {}
    for name, trainer in trainers.items():
        if trainer.get("program") not in PROGRAMS:
            raise ValueError(f"experiments.yaml: trainers: {name}: program must be one of {sorted(PROGRAMS)}")
        unknown = sorted(set(trainer.get("defaults") or {}) - _fields(trainer["args"]))
        if unknown:
            raise ValueError(f"experiments.yaml: trainers: {name}: defaults {unknown} are not fields of its args")
    return trainers


def _recipe(key: str, entry: dict, trainers: dict[str, dict]) -> Recipe:
    """A family's ``train:`` entry on one env, filled into its trainer."""
    name = entry.get("trainer")
    if name not in trainers:
        raise ValueError(f"experiments.yaml: {key}: train: trainer must be one of {sorted(trainers)}, got {name!r}")
    trainer = trainers[name]
    values = {**(trainer.get("defaults") or {}), **{k: v for k, v in entry.items() if k not in _RECIPE_KEYS}}
    wanted = _fields(trainer["args"]) - {"env", "seed", "run"}
    if set(values) != wanted:
        raise ValueError(
            f"experiments.yaml: {key}: train: trainer {name} takes the fields {sorted(wanted)}, got {sorted(values)}"
        )
    run = f"{trainer['runs']}/{{env}}_{entry.get('run', key)}_s{{seed}}"
    args = trainer["args"].format(env="{env}", seed="{seed}", run=run, **{k: str(v) for k, v in values.items()})
    return Recipe(program=trainer["program"], args=tuple(shlex.split(args)), run=run)


def _train(key: str, spec, envs, trainers: dict[str, dict]) -> tuple[dict[str, str], dict[str, Recipe]]:
    """``train:``: one entry for every env or one per env, each a trainer's or a recorded history."""
    if not isinstance(spec, dict):
        raise ValueError(f"experiments.yaml: {key}: train must be {{trainer: ...}} or {{history: ...}}, or one per env")
    if {"trainer", "history"} & set(spec):
        spec = {env: spec for env in envs}
    spec = _per_env(spec, envs, "train", key)
    train, recipes = {}, {}
    for env, entry in spec.items():
        if not isinstance(entry, dict) or ("trainer" in entry) == ("history" in entry):
            raise ValueError(f"experiments.yaml: {key}: train: {env}: give a trainer or a history, one of them")
        if "history" in entry:
            train[env] = str(entry["history"])
        else:
            recipes[env] = _recipe(key, entry, trainers)
            train[env] = recipes[env].template
    return train, recipes


def _experiment(key: str, entry: dict, trainers: dict[str, dict]) -> Experiment:
    envs = {env: tuple(int(s) for s in seeds) for env, seeds in entry["envs"].items()}
    status = _per_env(entry["status"], envs, "status", key)
    if not set(status.values()) <= set(STATUSES):
        raise ValueError(f"experiments.yaml: {key}: status must be one of {STATUSES}, got {status}")
    if entry.get("curves") not in CURVES:
        raise ValueError(f"experiments.yaml: {key}: curves must be one of {CURVES}")
    train, recipes = _train(key, entry["train"], envs, trainers)
    return Experiment(
        id=key,
        label=entry["label"],
        method=entry["method"],
        envs=envs,
        status=status,
        train=train,
        curves=entry.get("curves"),
        study=entry.get("study"),
        recipes=recipes,
    )


def load(path: Path = MANIFEST) -> Manifest:
    """Read and check the manifest (``ValueError`` naming the entry and the field)."""
    import yaml

    from baselines.registry import TASK_BASELINES

    data = yaml.safe_load(Path(path).read_text())
    evaluation = data["evaluation"]
    baselines = {name: bool(entry["headline"]) for name, entry in data["baselines"].items()}
    if list(baselines) != list(TASK_BASELINES):
        raise ValueError(
            "experiments.yaml: baselines must be the registry's designs of every task, in order: "
            f"{list(TASK_BASELINES)}"
        )
    trainers = _trainers(data)
    experiments = {key: _experiment(key, entry, trainers) for key, entry in data["experiments"].items()}
    suite = {key: _experiment(key, entry, trainers) for key, entry in (data.get("suite") or {}).items()}
    from riser_gym.registration import suite_env_ids

    for experiment in suite.values():
        unknown = sorted(set(experiment.envs) - set(suite_env_ids()))
        if unknown:
            raise ValueError(f"experiments.yaml: suite: {experiment.id}: {unknown} are not suite tasks")
    return Manifest(
        tasks=dict(evaluation["tasks"]),
        episodes=TEST_EPISODES,
        seed=TEST_SEED,
        reference=evaluation["reference"],
        trace=tuple(evaluation["trace"]),
        baselines=baselines,
        experiments=experiments,
        suite=suite,
    )
