"""Rebuild every table and plot of the benchmark from the committed models, driven by
``results/experiments.yaml``: deterministic on one machine (on another CPU the 8th significant
digit of an episode's metrics can differ; the tables print 4).

    python -m results.reproduce                 # evaluate, then tables, README, curves (~12 min on 2 cores)
    python -m results.reproduce --no-evaluate   # tables and README from the committed episodes.csv (seconds)
    python -m results.reproduce --train ID      # print the commands that train family ID (results/train.sh)

1. ``evaluate.py`` on each task of the manifest: every baseline of ``baselines/registry.py`` and
   every model the manifest lists (models trained on an earlier task version are scored on the
   current one), on the held-out seeds; writes ``results/<task>/``.
2. :mod:`results.aggregate`: ``benchmark.json``, ``benchmark.md``, ``legacy.md``,
   ``benchmark.png``, the README's headline and every quoted number.
3. The learning curves of the families with ``curves:`` (validation seeds 10000+), and APG's.
"""

from __future__ import annotations

import argparse
import subprocess
import sys

from results.manifest import RESULTS, ROOT, load


def _run(command: list[str]) -> None:
    print("+", " ".join(command), flush=True)
    subprocess.run(command, cwd=ROOT, check=True)


def evaluate_commands(manifest) -> list[list[str]]:
    """One ``evaluate.py`` command per task."""
    commands = []
    for task in manifest.tasks.values():
        commands.append(
            [
                sys.executable,
                "evaluate.py",
                "--env",
                task,
                "--policies",
                *manifest.baselines,
                *manifest.model_dirs(task),
                "--episodes",
                str(manifest.episodes),
                "--seed",
                str(manifest.seed),
                "--trace",
                *manifest.trace_policies(task),
                "--out",
                str((RESULTS / task).relative_to(ROOT)),
            ]
        )
    return commands


def train_commands(manifest, family: str) -> list[str]:
    """The shell commands that train ``family``: per env, the one trainer entry with the family's
    seeds, or the recorded history (one per seed where it takes ``{seed}``)."""
    experiment = manifest.families[family]
    out = []
    for env_id, seeds in experiment.envs.items():
        if env_id in experiment.recipes:
            out.append(f"bash results/train.sh {family} {env_id} {' '.join(map(str, seeds))}")
            continue
        template = experiment.train[env_id]
        if "{seed}" in template:
            out += [template.format(env=env_id, seed=seed) for seed in seeds]
        elif template not in out:
            out.append(template.format(env=env_id))
    return out


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-evaluate", action="store_true", help="reuse the committed results/<task>/episodes.csv")
    parser.add_argument("--no-curves", action="store_true", help="skip the learning curves")
    parser.add_argument("--train", metavar="ID", help="print the commands that train family ID, and stop")
    args = parser.parse_args(argv)
    manifest = load()
    if args.train:
        if args.train not in manifest.families:  # one line, as the CLIs answer
            parser.exit(
                2,
                f"results.reproduce: error: --train must be one of {', '.join(manifest.families)}; "
                f"got {args.train!r}\n",
            )
        print("\n".join(train_commands(manifest, args.train)))
        return
    if not args.no_evaluate:
        for command in evaluate_commands(manifest):
            _run(command)
    _run([sys.executable, "-m", "results.aggregate"])
    if not args.no_curves:
        _run([sys.executable, "-m", "results.learning_curves"])
        _run([sys.executable, "-m", "results.apg_curve"])


if __name__ == "__main__":
    main()
