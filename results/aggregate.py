"""Headline tables of the benchmark from evaluate.py's per-episode CSVs.

    python results/aggregate.py results/RiserVessel3D-v0 results/RiserVessel3DRandom-v0

A policy's score relative to the adaptive law is computed per episode, paired on the episode
seed. For the baselines the 95% Student-t interval is over the held-out episodes. For agents
trained with several seeds (run directories named ``..._s<seed>``) it is over the training
seeds: each seed's mean over the episodes is one sample (on the deterministic nominal task the
episodes are all alike, so the seeds are the only source of spread); the per-seed means are
listed beside it. Writes ``results/headline.md`` and ``results/headline.json``.
"""

from __future__ import annotations

import csv
import json
import math
import re
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from agents.evaluation import t_quantile_975

ORDER = ["zero", "pd", "sgn", "adaptive", "adaptive_pd"]


def group_name(label: str) -> tuple[str, int | None]:
    match = re.search(r"_s(\d+)$", label)
    if not match:
        return label, None
    base = label[: match.start()]
    base = re.sub(r"^RiserVessel3D(Random)?-v0_", "", base)
    return base.replace("_", " "), int(match.group(1))


def interval(values: np.ndarray) -> tuple[float, float]:
    mean = float(np.mean(values))
    if len(values) < 2:
        return mean, math.nan
    return mean, float(t_quantile_975(len(values) - 1) * np.std(values, ddof=1) / math.sqrt(len(values)))


def aggregate(eval_dir: Path) -> dict:
    rows = list(csv.DictReader(open(eval_dir / "episodes.csv")))
    reference = {int(r["seed"]): float(r["score"]) for r in rows if r["policy"] == "adaptive"}
    groups: dict[str, dict] = defaultdict(lambda: {"score": [], "relative": [], "chattering": [], "diverged": 0,
                                                   "per_seed": defaultdict(list)})  # fmt: skip
    for r in rows:
        name, train_seed = group_name(r["policy"])
        g = groups[name]
        score = float(r["score"])
        g["score"].append(score)
        g["relative"].append(score / reference[int(r["seed"])] - 1.0)
        g["chattering"].append(float(r["chattering"]))
        g["diverged"] += int(float(r["diverged"]))
        if train_seed is not None:
            g["per_seed"][train_seed].append(score / reference[int(r["seed"])] - 1.0)
    out = {}
    for name, g in groups.items():
        if g["per_seed"]:  # one sample per training seed
            relative = np.array([np.mean(v) for v in g["per_seed"].values()])
            per_seed_scores = np.array(g["score"]).reshape(len(relative), -1).mean(axis=1)
        else:
            relative, per_seed_scores = np.array(g["relative"]), np.array(g["score"])
        out[name] = {
            "score": interval(per_seed_scores),
            "relative": interval(relative),
            "samples": "training seeds" if g["per_seed"] else "episodes",
            "chattering": float(np.mean(g["chattering"])),
            "diverged": g["diverged"],
            "episodes": len(g["score"]),
            "per_seed_relative": {s: float(np.mean(v)) for s, v in sorted(g["per_seed"].items())},
        }
    return out


def main(dirs: list[str]) -> None:
    tables, everything = [], {}
    for d in dirs:
        eval_dir = Path(d)
        summary = json.loads((eval_dir / "summary.json").read_text())
        result = aggregate(eval_dir)
        everything[summary["env"]] = result
        names = [n for n in ORDER if n in result] + sorted(n for n in result if n not in ORDER)
        lines = [
            f"### `{summary['env']}`: {summary['episodes']} held-out episodes (seeds "
            f"{summary['seeds'][0]}-{summary['seeds'][1]}) per policy and training seed",
            "",
            "| policy | score (mean ± 95% CI) | vs adaptive law (paired, ± 95% CI) | CI over | per training seed | "
            "chattering [N/s] | diverged |",
            "|---|---|---|---|---|---|---|",
        ]
        for n in names:
            e = result[n]
            rel = "reference" if n == "adaptive" else f"{100 * e['relative'][0]:+.1f}% ± {100 * e['relative'][1]:.1f}%"
            seeds = ", ".join(f"{100 * v:+.0f}%" for v in e["per_seed_relative"].values()) or "-"
            lines.append(
                f"| {n} | {e['score'][0]:.4g} ± {e['score'][1]:.2g} | {rel} | {e['samples']} | {seeds} | "
                f"{e['chattering']:.3g} | "
                f"{e['diverged']}/{e['episodes']} |"
            )
        tables.append("\n".join(lines))
    Path("results/headline.md").write_text("\n\n".join(tables) + "\n")
    Path("results/headline.json").write_text(json.dumps(everything, indent=1))
    print("\n\n".join(tables))


if __name__ == "__main__":
    main(sys.argv[1:])
