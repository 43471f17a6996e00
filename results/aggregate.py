"""Headline tables of the benchmark from evaluate.py's per-episode CSVs.

    python results/aggregate.py results/RiserVessel3D-v1 results/RiserVessel3DRandom-v1

A policy's score relative to the adaptive law is computed per episode, paired on the episode
seed. For the baselines the 95% Student-t interval is over the held-out episodes. For agents
trained with several seeds (run directories named ``..._s<seed>``) it is over the training
seeds: each seed's mean over the episodes is one sample (on the deterministic nominal task the
episodes are all alike, so the seeds are the only source of spread); the per-seed means are
listed beside it. Writes ``results/headline.md`` and ``results/headline.json``, and the
README's headline table (between its ``headline:table`` markers) from the JSON: the README
is never edited by hand there (``tests/project/test_results.py`` checks that the two agree).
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

from agents.reporting import interval

ORDER = ["zero", "pd", "sgn", "adaptive", "adaptive_pd", "lqg", "adaptive_kf", "sgn_kf", "pd_kf"]
ROOT = Path(__file__).resolve().parents[1]
#: The README's names of the policies (group names of :func:`group_name`); others print as they are.
LABELS = {
    "zero": "zero control",
    "pd": "tuned PD",
    "sgn": "sgn law (58)-(61)",
    "adaptive": "**adaptive law (14)-(21)**",
    "adaptive_pd": "adaptive law + tuned PD",
    "adaptive_kf": "adaptive law on Kalman-filter rates",
    "sgn_kf": "sgn law on Kalman-filter rates",
    "pd_kf": "tuned PD on Kalman-filter rates",
    "lqg": "**LQG** (Kalman filter + LQR on the env's cost)",
    "ppo scratch": "**PPO from scratch, the recipe (1 s decisions ramped in), 2M env steps**",
    "ppo scratch hold": "PPO from scratch, the recipe with held decisions (before the ramp), 2M env steps",
    "apg": "**APG**: MLP trained through the differentiable model, 400 updates",
    "apg residual": "APG, residual on the adaptive law (alpha 0.5), 400 updates",
    "apg residual rate50": "APG, residual on the adaptive law, rate cost x50 in training",
    "apg residual on pd": "APG, residual on the tuned PD (through the law), 5 s windows",
    "apg residual on pd w200": "APG, residual on the tuned PD (through the law), 20 s windows",
    "apg residual on pd w500": "APG, residual on the tuned PD (through the law), 50 s windows",
    "apg residual on lqg": "APG, residual on LQG (the law held constant), 5 s windows",
    "sac scratch": "**SAC from scratch, the recipe (force bounded to 15 % of the limits), 1M env steps**",
    "sac scratch unbounded": "SAC from scratch, the recipe before the force bound, 300k env steps",
    "td3 scratch": "TD3 from scratch, SAC's fixes and the force bound, 1M env steps",
    "ppo lstm scratch": "recurrent PPO (LSTM) from scratch, PPO's recipe, 2M env steps",
    "ppo residual horizon 2M": "**residual PPO on the adaptive law, gamma 0.999, GAE lambda 0.99 (its recipe), 2M**",
    "ppo residual recipe 2M": "residual PPO on the adaptive law, gamma 0.99 (the random task's recipe), 2M",
    "ppo residual recipe 1M": "residual PPO on the adaptive law, gamma 0.99, 1M",
    "ppo residual recipe 2M on pd": "residual PPO on the tuned PD, gamma 0.99, 2M",
    "sac residual recipe": "residual SAC on the adaptive law, the recipe (alpha 0.1), 300k",
    "sac residual recipe on pd": "residual SAC on the tuned PD, the recipe (alpha 0.1), 300k",
    "td3 residual recipe": "residual TD3 on the adaptive law, the recipe (alpha 0.1, policy delay 8), 300k",
    "td3 residual recipe on pd": "residual TD3 on the tuned PD, the recipe (alpha 0.1, policy delay 8), 300k",
    "ppo plain": "PPO from scratch, 50k",
    "sac plain": "SAC from scratch, 50k",
    "sac residual": "residual SAC, 50k",
    "ppo residual": "residual PPO, 50k",
    "ppo residual 150k": "residual PPO, 150k",
    "ppo residual lr3e-5 150k": "residual PPO, lr 3e-5, 150k",
    "ppo residual smooth 150k": "residual PPO, smoothing 0.9, 150k",
    "ppo residual on pd": "residual PPO on the tuned PD, 50k",
    "ppo residual smooth on pd": "residual PPO on the tuned PD, smoothing 0.9, 50k",
}
README_MARKERS = ("<!-- headline:table -->", "<!-- /headline:table -->")


def group_name(label: str) -> tuple[str, int | None]:
    match = re.search(r"_s(\d+)$", label)
    if not match:
        return label, None
    base = label[: match.start()]
    base = re.sub(r"^RiserVessel3D(Random)?-v\d+_", "", base)
    return base.replace("_", " "), int(match.group(1))


def _cell(entry: dict | None, reference: bool) -> str:
    """One README cell: score, relative score with its interval, and the diverged episodes."""
    if entry is None:
        return "-"
    score = f"{entry['score'][0]:.4g}"
    if reference:
        text = f"{score} (reference)"
    else:
        rel, half = 100 * entry["relative"][0], 100 * entry["relative"][1]
        if math.isnan(half):  # one training seed: no interval across seeds
            text = f"{score} ({rel:+.0f}%, 1 seed)"
        else:
            text = f"{score} ({rel:+.0f}%)" if half == 0 else f"{score} ({rel:+.0f}% ± {half:.0f}%)"
    if entry["diverged"]:
        text += f", **{entry['diverged']}/{entry['episodes']} diverged**"
    return text


def readme_table(headline: dict) -> str:
    """The README's headline table (one column per task) from ``results/headline.json``."""
    envs = list(headline)
    names = list(dict.fromkeys(n for env in envs for n in headline[env]))
    known = list(LABELS)
    names = [n for n in known if n in names] + sorted(n for n in names if n not in known)
    lines = [
        "| policy | " + " | ".join(f"`{env}` score (vs adaptive)" for env in envs) + " |",
        "|---|" + "---|" * len(envs),
    ]
    for n in names:
        cells = [_cell(headline[env].get(n), n == "adaptive") for env in envs]
        lines.append(f"| {LABELS.get(n, n)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def write_readme_table(headline: dict, readme: Path = ROOT / "README.md") -> None:
    text = readme.read_text()
    start, end = README_MARKERS
    if start not in text or end not in text:
        raise SystemExit(f"aggregate.py: error: {readme} lacks the markers {start} ... {end}")
    head, rest = text.split(start, 1)
    _, tail = rest.split(end, 1)
    readme.write_text(f"{head}{start}\n{readme_table(headline)}\n{end}{tail}")


def aggregate(eval_dir: Path, reference_name: str = "adaptive") -> dict:
    """Each policy group's score and its paired score relative to ``reference_name`` on the same
    episodes (over the training seeds for an agent, over the episodes for a baseline)."""
    rows = list(csv.DictReader(open(eval_dir / "episodes.csv")))
    reference = {int(r["seed"]): float(r["score"]) for r in rows if r["policy"] == reference_name}
    groups: dict[str, dict] = defaultdict(
        lambda: {"score": [], "relative": [], "chattering": [], "diverged": 0, "per_seed": defaultdict(list)}
    )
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
        versus_pd = aggregate(eval_dir, "pd")
        for name, entry in result.items():
            entry["relative_to_pd"] = versus_pd[name]["relative"]
        everything[summary["env"]] = result
        names = [n for n in ORDER if n in result] + sorted(n for n in result if n not in ORDER)
        lines = [
            f"### `{summary['env']}`: {summary['episodes']} held-out episodes (seeds "
            f"{summary['seeds'][0]}-{summary['seeds'][1]}) per policy and training seed",
            "",
            "| policy | score (mean ± 95% CI) | vs adaptive law (paired, ± 95% CI) | vs tuned PD (paired) | CI over "
            "| per training seed (vs adaptive) | chattering [N/s] | diverged |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for n in names:
            e = result[n]
            rel = "reference" if n == "adaptive" else f"{100 * e['relative'][0]:+.1f}% ± {100 * e['relative'][1]:.1f}%"
            pd_rel = e["relative_to_pd"]
            rel_pd = "reference" if n == "pd" else f"{100 * pd_rel[0]:+.1f}% ± {100 * pd_rel[1]:.1f}%"
            seeds = ", ".join(f"{100 * v:+.0f}%" for v in e["per_seed_relative"].values()) or "-"
            lines.append(
                f"| {n} | {e['score'][0]:.4g} ± {e['score'][1]:.2g} | {rel} | {rel_pd} | {e['samples']} | {seeds} | "
                f"{e['chattering']:.3g} | "
                f"{e['diverged']}/{e['episodes']} |"
            )
        tables.append("\n".join(lines))
    (ROOT / "results/headline.md").write_text("\n\n".join(tables) + "\n")
    (ROOT / "results/headline.json").write_text(json.dumps(everything, indent=1))
    write_readme_table(json.loads((ROOT / "results/headline.json").read_text()))
    print("\n\n".join(tables))


if __name__ == "__main__":
    main(sys.argv[1:])
