"""Learning curves: the periodic evaluation score of training runs against env steps.

    python -m results.learning_curves                         # the manifest's families
    python -m results.learning_curves --out OUT RUN_DIR ...   # any train.py runs (the studies')

The first form writes ``results/curves/<env>_<id>.{csv,png}`` for each family of
``results/experiments.yaml`` with ``curves: validation`` and each env it was trained on. Each run
directory is a ``train.py`` run (its ``config.json`` and ``evaluations.json``: the score on the
fixed validation seeds 10000+ every ``--eval-freq`` steps). Runs whose names end in
``_s<seed>`` are grouped over their seeds: the curve is the mean with a 95% Student-t interval,
and the interquartile mean (IQM) with its 95% bootstrap interval over the seeds (rliable,
:mod:`agents.reporting`) where a group has four seeds or more. The x axis is env steps of the
0.1 s task (agent steps times ``action_repeat``). Horizontal lines: the baselines' scores on the
same validation seeds (zero, adaptive, PD, LQG), computed here. Writes ``OUT.csv`` and ``OUT.png``.
"""

from __future__ import annotations

import argparse
import csv
import json
import re
from collections import defaultdict
from pathlib import Path

import numpy as np

from agents.reporting import iqm_interval, summarize

#: The baselines drawn as horizontal lines.
BASELINES = ("zero", "adaptive", "pd", "lqg")


def read_runs(run_dirs) -> dict[str, list[dict]]:
    """``{group: [{steps, score} per seed]}`` from the run directories."""
    groups: dict[str, list] = defaultdict(list)
    for d in run_dirs:
        d = Path(d)
        config = json.loads((d / "config.json").read_text())
        history = json.loads((d / "evaluations.json").read_text())
        repeat = int(config.get("action_repeat", 1))
        group = re.sub(r"_s\d+$", "", d.name)
        groups[group].append(
            {
                "steps": np.array([h["timesteps"] * repeat for h in history]),
                "score": np.array([h["score"] for h in history]),
                "env": config["env"],
                "eval_seed": config.get("eval_seed", 10000),
                "eval_episodes": config.get("eval_episodes", 4),
            }
        )
    return groups


def baseline_scores(env_id: str, seed: int, episodes: int) -> dict[str, float]:
    from agents.evaluation import run_episodes
    from agents.factory import load_policy

    out = {}
    for name in BASELINES:
        policy, venv = load_policy(name, env_id, episodes)
        metrics, _ = run_episodes(policy, venv, seed)
        out[name] = float(np.mean(metrics["score"]))
    return out


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="output path without extension (with RUN_DIRs)")
    parser.add_argument("runs", nargs="*", help="train.py run directories (default: the manifest's families)")
    args = parser.parse_args(argv)
    if bool(args.out) != bool(args.runs):
        parser.error("--out and RUN_DIRs go together")
    if args.runs:
        curves(args.out, args.runs)
        return
    from results.manifest import RESULTS, load

    for experiment in load().experiments.values():
        if experiment.curves == "validation":
            for env_id in experiment.envs:
                curves(RESULTS / "curves" / f"{env_id}_{experiment.id}", experiment.model_dirs(env_id))


def curves(out, runs) -> None:
    """Write ``out.csv`` and ``out.png`` from the run directories ``runs``."""
    groups = read_runs(runs)
    first = next(iter(groups.values()))[0]
    lines = baseline_scores(first["env"], first["eval_seed"], first["eval_episodes"])
    rows = []
    drawn = {}
    for group, runs in groups.items():
        steps = sorted(set.intersection(*(set(r["steps"].tolist()) for r in runs)))
        scores = np.array([[r["score"][list(r["steps"]).index(s)] for s in steps] for r in runs])  # (seeds, k)
        stats = [summarize(scores[:, k]) for k in range(len(steps))]
        mean, half = np.array([st["mean"] for st in stats]), np.array([st["ci95"] for st in stats])
        n = len(runs)
        drawn[group] = (np.array(steps), mean, half, n)
        for k, s in enumerate(steps):
            row = {"run": group, "env_steps": s, "seeds": n, "mean": mean[k], "ci95": half[k]}
            if n >= 4:
                row["iqm"], row["iqm_low"], row["iqm_high"] = iqm_interval(scores[:, k])
            rows.append(row)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fields = ["run", "env_steps", "seeds", "mean", "ci95", "iqm", "iqm_low", "iqm_high"]
    with open(out.with_suffix(".csv"), "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
        for name, value in lines.items():
            writer.writerow({"run": f"baseline:{name}", "mean": value})

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for group, (steps, mean, half, n) in drawn.items():
        (line,) = ax.plot(steps, mean, marker=".", label=f"{group} ({n} seed{'s' if n > 1 else ''})")
        if n > 1 and np.all(np.isfinite(half)):
            # the log axis cannot show an interval that reaches below zero: cut at a tenth of the mean
            ax.fill_between(steps, np.maximum(mean - half, mean / 10), mean + half, color=line.get_color(), alpha=0.2)
    for name, value in lines.items():
        ax.axhline(value, linestyle="--", linewidth=1, color="gray")
        ax.text(ax.get_xlim()[0], value, f" {name} {value:.4g}", va="bottom", fontsize=8, color="gray")
    ax.set_yscale("log")
    ax.set_xlabel("env steps (0.1 s)")
    ax.set_ylabel("validation score (episode cost, lower is better)")
    ax.set_title(f"{first['env']}: seeds {first['eval_seed']}+ x {first['eval_episodes']}")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out.with_suffix(".png"), dpi=90)
    plt.close(fig)
    print(f"wrote {out.with_suffix('.csv')}, {out.with_suffix('.png')}")


if __name__ == "__main__":
    main()
