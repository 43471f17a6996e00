"""Train an experiment family of ``results/experiments.yaml``, one run per seed, and copy each model
to where the evaluation and the tables find it.

    bash results/train.sh <family> <env id> <seed> [<seed> ...]            # train (resumable)
    bash results/train.sh <family> <env id> <seed> [<seed> ...] --dry-run  # print the commands

A family's ``train:`` entry fills one of the manifest's ``trainers:`` (a program and the arguments
its families share; :class:`results.manifest.Recipe`). For each seed the program runs in the run
directory the recipe names; a run directory that exists is resumed (``train.py --resume``; a
finished ``agents.apg`` run is kept, and an unfinished one continues from its last batch's
checkpoint by the same command).
The model's files are then copied into ``results/models/<env>_<family>_s<seed>/``. A family
trained before the trainers existed keeps its command as a recorded ``history:``, which this
refuses to run.
"""

from __future__ import annotations

import argparse
import shlex
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from results.manifest import MODELS, PROGRAMS, ROOT, Experiment, Manifest, load

PROG = "results/train.sh"


@dataclass(frozen=True)
class Step:
    """One seed's work: its program (a key of :data:`results.manifest.PROGRAMS`), the command to run
    (``None``: a finished run, kept), the run directory and the model directory it is copied to,
    both relative to the repository root."""

    program: str
    command: list[str] | None
    run: Path
    model: Path


def plan(experiment: Experiment, env_id: str, seeds: list[int], root: Path = ROOT) -> list[Step]:
    """The steps that train ``experiment`` on ``env_id`` for each seed, given the run directories
    that already exist under ``root``."""
    recipe = experiment.recipes[env_id]
    program = PROGRAMS[recipe.program]
    steps = []
    for seed in seeds:
        run = recipe.run_dir(env_id, seed)
        command = recipe.command(env_id, seed)
        if (root / run / program.marker).exists():
            command = None if program.resume is None else [a.format(run=run) for a in program.resume]
        model = (MODELS / experiment.run_name(env_id, seed)).relative_to(ROOT)
        steps.append(Step(recipe.program, command, Path(run), model))
    return steps


def describe(step: Step) -> list[str]:
    """The step as the lines ``--dry-run`` prints: the command (or why none), then the copy."""
    program = PROGRAMS[step.program]
    files = " ".join(program.model_files)
    if program.optional_files:
        files += f" ({' '.join(program.optional_files)} where written)"
    first = shlex.join(step.command) if step.command else f"# {step.run} is finished: kept"
    return [first, f"# then copy {files} from {step.run}/ to {step.model}/"]


def execute(step: Step, root: Path = ROOT) -> None:
    """Run the step's command (in ``root``, with this interpreter) and copy the model."""
    if step.command:
        command = [sys.executable, *step.command[1:]] if step.command[0] == "python" else step.command
        print("+", shlex.join(step.command), flush=True)
        subprocess.run(command, cwd=root, check=True)
    program = PROGRAMS[step.program]
    model = root / step.model
    model.mkdir(parents=True, exist_ok=True)
    for name in program.model_files:
        shutil.copy(root / step.run / name, model / name)
    for name in program.optional_files:
        if (root / step.run / name).exists():
            shutil.copy(root / step.run / name, model / name)
    print(f"copied {step.run} to {step.model}", flush=True)


def _refuse(message: str) -> None:
    print(f"{PROG}: {message}", file=sys.stderr)
    raise SystemExit(2)


def resolve(manifest: Manifest, family: str, env_id: str, seeds: list[str]) -> tuple[Experiment, list[int]]:
    """The family and the seeds, or a one-line refusal (exit 2) naming the argument and what it may be."""
    trainable = [key for key, e in manifest.families.items() if e.recipes]
    if family not in manifest.families:
        _refuse(f"family must be one of {', '.join(trainable)}; got {family!r}")
    experiment = manifest.families[family]
    if env_id not in experiment.envs:
        _refuse(
            f"env must be one of {', '.join(experiment.envs)} for {family} (its envs in results/experiments.yaml); "
            f"got {env_id!r}"
        )
    if env_id not in experiment.recipes:
        _refuse(f"{family} on {env_id} has no trainer; it was trained by the recorded `{experiment.train[env_id]}`")
    bad = [s for s in seeds if not s.isdigit()]
    if bad:
        _refuse(f"seed must be a whole number >= 0; got {bad[0]!r}")
    return experiment, [int(s) for s in seeds]


def main(argv=None, root: Path = ROOT) -> None:
    """The command line; ``root`` is where run directories are looked for and written."""
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0].replace("\n", " "))
    parser.add_argument("family", help="an experiment family of results/experiments.yaml (its key)")
    parser.add_argument("env", help="the env id to train on: one of the family's envs")
    parser.add_argument("seeds", nargs="+", metavar="seed", help="training seeds, one run each")
    parser.add_argument("--dry-run", action="store_true", help="print the commands and copies, run nothing")
    args = parser.parse_args(argv)
    manifest = load()
    experiment, seeds = resolve(manifest, args.family, args.env, args.seeds)
    unlisted = [s for s in seeds if s not in experiment.envs[args.env]]
    if unlisted:
        print(
            f"{PROG}: note: seeds {unlisted} are not {args.family}'s on {args.env} in results/experiments.yaml; "
            "add them there to evaluate the models",
            file=sys.stderr,
        )
    for step in plan(experiment, args.env, seeds, root):
        if args.dry_run:
            print("\n".join(describe(step)))
        else:
            execute(step, root)


if __name__ == "__main__":
    main()
