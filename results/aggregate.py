"""The benchmark's tables and figure, generated from evaluate.py's per-episode CSVs and the manifest.

    python -m results.aggregate            # after python -m results.reproduce has evaluated

One row per task and experiment family (``results/experiments.yaml``) or baseline
(``baselines/registry.py``). A row's score relative to the adaptive law is computed per episode,
paired on the episode seed. For a baseline the 95 % Student-t interval is over the held-out
episodes; for a trained family it is over the training seeds (each seed's mean over the episodes
is one sample: on the deterministic nominal task the episodes are all alike, so the seeds are the
only spread). The interquartile mean of the same samples of the cost normalised by the law's,
with its 95 % bootstrap interval (rliable, :mod:`agents.reporting`), is the figure's.

Writes, from the rows (``results/benchmark.json``):

- ``results/benchmark.md``: every current and ablation row, uniform columns, with the budget read
  from the models' ``config.json`` / ``apg.json`` and links to the models;
- ``results/legacy.md``: the ``-v0`` rows;
- ``results/benchmark.png``: the headline rows' IQM intervals;
- the README's headline table (between its ``headline:table`` markers): the headline baselines
  and each method's current row;
- every quoted number in README.md and results/README.md, written
  ``<!--q TASK ROW FIELD-->value<!---->`` (TASK ``nominal``/``random``, ROW a baseline name or
  experiment id, FIELD one of :data:`QUOTE_FIELDS`): the prose is never edited by hand there.

``tests/project/test_results.py`` checks that every generated file is what this module makes
from the committed CSVs.
"""

from __future__ import annotations

import csv
import json
import math
import re
from collections import defaultdict
from pathlib import Path

import numpy as np

from agents.reporting import format_percent, format_stat, interval, iqm_interval
from agents.run import RunConfig
from results.manifest import MODELS, RESULTS, ROOT, Manifest, load
from riser_gym.protocol import VALIDATION_SEED

README_MARKERS = ("<!-- headline:table -->", "<!-- /headline:table -->")
FIGURE_MARKERS = ("<!-- headline:figure -->", "<!-- /headline:figure -->")
QUOTE = re.compile(r"<!--q (\S+?) (\S+?) (\S+?)-->(.*?)<!---->", re.DOTALL)
PAGES_WITH_QUOTES = (ROOT / "README.md", RESULTS / "README.md")
BENCHMARK_JSON = RESULTS / "benchmark.json"
HEADLINE_ROWS = 12  # the bound: the README's table is the result at a glance


# ---------------------------------------------------------------- rows from the CSVs


def _budget(model_dir: Path) -> str:
    """The training budget a model's own record states: env steps (agent steps times the action
    repeat) for an SB3 run, updates for APG."""
    if (model_dir / "config.json").exists():
        return f"{_count(RunConfig.load(model_dir).env_steps)} env steps"
    c = json.loads((model_dir / "apg.json").read_text())
    return f"{c['iterations']} updates of {c['window'] / 10:g} s windows"


def _count(n: int) -> str:
    if n >= 1_000_000 and n % 100_000 == 0:
        return f"{n / 1e6:g}M"
    if n >= 1000 and n % 1000 == 0:
        return f"{n // 1000}k"
    return str(n)


def evaluate_rows(eval_dir: Path, manifest: Manifest, models: Path = MODELS) -> dict[str, dict]:
    """``{row: entry}`` for one task from its ``episodes.csv`` (``eval_dir`` is named after the
    task): each baseline and each experiment family, paired with the reference (and the tuned PD)
    on the same episodes; the families' budgets from their models under ``models``."""
    rows = list(csv.DictReader(open(eval_dir / "episodes.csv")))
    by_policy: dict[str, dict[int, dict]] = defaultdict(dict)
    for r in rows:
        by_policy[r["policy"]][int(r["seed"])] = r
    reference = {s: float(r["score"]) for s, r in by_policy[manifest.reference].items()}
    pd_scores = {s: float(r["score"]) for s, r in by_policy["pd"].items()}
    episodes = sorted(reference)
    groups: dict[str, list[tuple[int | None, str]]] = defaultdict(list)  # row -> [(train seed, policy)]
    for policy in by_policy:
        if policy in manifest.baselines:
            groups[policy].append((None, policy))
        else:
            experiment, _, seed = manifest.locate(policy)
            groups[experiment.id].append((seed, policy))
    out = {}
    for name in [*manifest.baselines, *manifest.experiments]:
        if name not in groups:
            continue
        members = sorted(groups[name], key=lambda m: (m[0] is None, m[0]))
        score = np.array([[float(by_policy[p][s]["score"]) for s in episodes] for _, p in members])  # (seeds, eps)
        ratio = score / np.array([reference[s] for s in episodes])
        ratio_pd = score / np.array([pd_scores[s] for s in episodes])
        trained = members[0][0] is not None
        # one sample per training seed for a family, per episode for a baseline
        samples = (lambda m: m.mean(axis=1)) if trained else (lambda m: m[0])
        point, low, high = iqm_interval(samples(ratio))
        entry = {
            "kind": "experiment" if trained else "baseline",
            "score": interval(samples(score)),
            "relative": interval(samples(ratio) - 1.0),
            "relative_to_pd": interval(samples(ratio_pd) - 1.0),
            "iqm_normalized": [point, low, high],
            "samples": "training seeds" if trained else "episodes",
            "chattering": float(np.mean([float(by_policy[p][s]["chattering"]) for _, p in members for s in episodes])),
            "diverged": int(sum(int(float(by_policy[p][s]["diverged"])) for _, p in members for s in episodes)),
            "episodes": int(score.size),
            "seeds": [m[0] for m in members] if trained else [],
            "per_seed_relative": {str(m[0]): float(v) for m, v in zip(members, ratio.mean(axis=1) - 1.0, strict=True)}
            if trained
            else {},
        }
        if trained:
            experiment = manifest.experiments[name]
            env_id = experiment.env_for(eval_dir.name)
            budgets = {_budget(models / experiment.run_name(env_id, s)) for s in entry["seeds"]}
            entry.update(trained_on=env_id, status=experiment.status[env_id], budget=" / ".join(sorted(budgets)))
        out[name] = entry
    return out


def aggregate(manifest: Manifest | None = None) -> dict[str, dict]:
    """``{task: {row: entry}}`` for every task of the manifest, from ``results/<task>/``."""
    manifest = manifest or load()
    return {task: evaluate_rows(RESULTS / task, manifest) for task in manifest.tasks.values()}


# ---------------------------------------------------------------- the texts


def _seed_count(entry: dict) -> str:
    n = len(entry["seeds"])
    return f"{n} seed" + ("s" if n != 1 else "")


def _relative(entry: dict, key: str = "relative", digits: int = 0) -> str:
    """``-57% ± 1%``; no interval where the samples are identical (the nominal task's
    baselines) or a family has one seed."""
    value, half = entry[key]
    return format_percent(value, math.nan if half == 0 else half, digits)


def _cell(entry: dict | None, reference: bool) -> str:
    """One README cell: score, relative score with its interval, and the diverged episodes."""
    if entry is None:
        return "-"
    score = f"{entry['score'][0]:.4g}"
    if reference:
        text = f"{score} (reference)"
    else:
        rel = _relative(entry)
        if entry["kind"] == "experiment" and len(entry["seeds"]) == 1:
            text = f"{score} ({rel}, 1 seed)"
        else:
            text = f"{score} ({rel})"
    if entry["diverged"]:
        text += f", **{entry['diverged']}/{entry['episodes']} diverged**"
    return text


def headline_rows(manifest: Manifest) -> list[tuple[str, dict[str, str]]]:
    """``[(label, {task: row})]``: the headline baselines, then each method's current row per task."""
    from baselines.registry import BASELINES

    rows = []
    for name, headline in manifest.baselines.items():
        if headline:
            label = BASELINES[name].label
            label = f"**{label}**" if name == manifest.reference else label
            rows.append((label, {task: name for task in manifest.tasks.values()}))
    methods: dict[str, dict[str, str]] = {}
    for experiment in manifest.experiments.values():
        for task in manifest.tasks.values():
            env_id = experiment.env_for(task)
            if env_id is not None and experiment.status[env_id] == "current":
                if task in methods.setdefault(experiment.method, {}):
                    raise ValueError(f"experiments.yaml: two current {experiment.method} rows on {task}")
                methods[experiment.method][task] = experiment.id
    rows += [(method, cells) for method, cells in methods.items()]
    if len(rows) > HEADLINE_ROWS:
        raise ValueError(f"the headline has {len(rows)} rows, at most {HEADLINE_ROWS}")
    return rows


def readme_table(benchmark: dict, manifest: Manifest) -> str:
    """The README's headline table (one column per task)."""
    tasks = list(manifest.tasks.values())
    lines = [
        "| policy | " + " | ".join(f"`{task}` score (vs adaptive)" for task in tasks) + " |",
        "|---|" + "---|" * len(tasks),
    ]
    for label, cells in headline_rows(manifest):
        texts = [_cell(benchmark[t].get(cells.get(t, "")), cells.get(t) == manifest.reference) for t in tasks]
        lines.append(f"| {label} | " + " | ".join(texts) + " |")
    return "\n".join(lines)


def _row_label(name: str, manifest: Manifest) -> tuple[str, str]:
    """``(method, label)`` of a row."""
    from baselines.registry import BASELINES

    if name in manifest.baselines:
        return "baseline", BASELINES[name].label
    experiment = manifest.experiments[name]
    return experiment.method, experiment.label


def _models(name: str, entry: dict, manifest: Manifest, page_dir: Path) -> str:
    experiment = manifest.experiments[name]
    links = []
    for seed in entry["seeds"]:
        target = (MODELS / experiment.run_name(entry["trained_on"], seed)).relative_to(page_dir)
        links.append(f"[{seed}]({target.as_posix()})")
    return " ".join(links)


def _table(benchmark: dict, manifest: Manifest, statuses: tuple[str, ...], page_dir: Path) -> str:
    """One section per task, one uniform row per baseline and family of the given statuses."""
    sections = []
    for task in manifest.tasks.values():
        lines = [
            f"### `{task}`",
            "",
            "| method | row | status | score (mean ± 95% CI) | vs adaptive law (paired) | vs tuned PD (paired) "
            "| IQM of cost / law's [95% CI] | chattering [N/s] | diverged | budget | training seeds (models) |",
            "|---|---|---|---|---|---|---|---|---|---|---|",
        ]
        for name, entry in benchmark[task].items():
            baseline = entry["kind"] == "baseline"
            if baseline and "legacy" in statuses or not baseline and entry["status"] not in statuses:
                continue
            method, label = _row_label(name, manifest)
            status = "reference" if name == manifest.reference else ("baseline" if baseline else entry["status"])
            rel = "reference" if name == manifest.reference else _relative(entry, digits=1)
            rel_pd = "reference" if name == "pd" else _relative(entry, "relative_to_pd", digits=1)
            point, low, high = entry["iqm_normalized"]
            stat = {"mean": entry["score"][0], "ci95": entry["score"][1]}
            seeds = "-" if baseline else _models(name, entry, manifest, page_dir)
            lines.append(
                f"| {method} | {label} (`{name}`) | {status} | {format_stat(stat, digits=4)} | {rel} | {rel_pd} "
                f"| {point:.3f} [{low:.3f}, {high:.3f}] | {entry['chattering']:.3g} "
                f"| {entry['diverged']}/{entry['episodes']} | {entry.get('budget', '-')} | {seeds} |"
            )
        sections.append("\n".join(lines))
    return "\n\n".join(sections)


def _protocol(manifest: Manifest) -> str:
    last = manifest.seed + manifest.episodes - 1
    return (
        f"Episode cost (lower is better) on {manifest.episodes} held-out episodes per model (seeds "
        f'{manifest.seed}-{last}; models were selected on validation seeds {VALIDATION_SEED}+). "vs" columns are '
        "paired on the episode seed; the 95% Student-t interval is over the training seeds for a trained "
        "row (each seed's mean over the episodes is one sample; none with one seed) and over the episodes "
        "for a baseline (the nominal task is deterministic: no spread). The IQM column is the "
        "interquartile mean of the episode cost divided by the adaptive law's on the same episode, with "
        "its 95% bootstrap interval over the same samples (rliable). The budget is read from "
        "each model's `config.json` (`apg.json`)."
    )


def benchmark_md(benchmark: dict, manifest: Manifest) -> str:
    """``results/benchmark.md``: the current and ablation rows, and how each family was trained."""
    lines = [
        "# Benchmark",
        "",
        "Generated by `python -m results.aggregate` (run by `bash results/reproduce.sh`) from "
        "[`experiments.yaml`](experiments.yaml) and the held-out evaluations `<task>/episodes.csv`; "
        "do not edit. The headline rows are in the [README](../README.md); the `-v0` rows in "
        "[`legacy.md`](legacy.md); what each study measured in [`studies/`](studies/).",
        "",
        _protocol(manifest),
        "",
        "![IQM of each headline row's cost relative to the adaptive law](benchmark.png)",
        "",
        _table(benchmark, manifest, ("current", "ablation"), RESULTS),
        "",
        "### How each family was trained",
        "",
        "`bash results/train.sh <id> <env> <seed> ...` runs each command from its family's trainer in "
        "[`experiments.yaml`](experiments.yaml) (`{env}` and `{seed}` as in the table; a run directory that exists "
        "is resumed) and copies the model to `models/<env>_<id>_s<seed>/`; a recorded command (`git checkout ...`) "
        "is the history of a family no trainer reproduces.",
        "",
        "| id | method | command | study |",
        "|---|---|---|---|",
    ]
    for experiment in manifest.experiments.values():
        if set(experiment.status.values()) == {"legacy"}:
            continue
        commands = sorted(set(experiment.train.values()))
        if len(commands) == 1:
            command = f"`{commands[0]}`"
        else:
            command = "; ".join(f"{env}: `{cmd}`" for env, cmd in experiment.train.items())
        study = f"[{Path(experiment.study).stem}]({experiment.study})" if experiment.study else "-"
        if experiment.curves == "validation":
            curves = [f"curves/{env}_{experiment.id}.png" for env in experiment.envs]
            study += (
                " (curves: "
                + ", ".join(
                    f"[{manifest.alias(_task(env, manifest))}]({c})"
                    for env, c in zip(experiment.envs, curves, strict=True)
                )
                + ")"
            )
        elif experiment.curves == "apg":
            study += " ([curves](curves/apg.png))"
        command = command.replace("|", "\\|")
        lines.append(f"| `{experiment.id}` | {experiment.method} | {command} | {study} |")
    return "\n".join(lines) + "\n"


def _task(env_id: str, manifest: Manifest) -> str:
    """The evaluated task of a training env id."""
    from results.manifest import task_name

    return next(t for t in manifest.tasks.values() if task_name(t) == task_name(env_id))


def legacy_md(benchmark: dict, manifest: Manifest) -> str:
    """``results/legacy.md``: the agents of the ``-v0`` era, scored on the current tasks."""
    commands = sorted(
        {cmd for e in manifest.experiments.values() for env, cmd in e.train.items() if e.status[env] == "legacy"}
    )
    return "\n".join(
        [
            "# Legacy rows: the `-v0` agents",
            "",
            "Generated by `python -m results.aggregate`; do not edit. The first agents of the benchmark, "
            "trained on the `-v0` tasks for 50-150k env steps with the library defaults of the time "
            "(their best-model selection used the `-v0` score) and scored here on the current tasks, "
            "which differ only on crashed episodes (since `-v1` a crash is charged the limit's cost for "
            "the rest of the episode: [CHANGELOG](../CHANGELOG.md)). From scratch they diverge. What was "
            "tried then and how it read: [`studies/early_residual.md`](studies/early_residual.md).",
            "",
            _protocol(manifest),
            "",
            _table(benchmark, manifest, ("legacy",), RESULTS),
            "",
            "Trained by "
            + ", ".join(f"`{c}`" for c in commands)
            + ", then copied into `models/` by `results/collect.sh` (removed since: "
            + "`git show 49ef919:results/collect.sh`).",
            "",
        ]
    )


# ---------------------------------------------------------------- quotes in the prose

QUOTE_FIELDS = ("score", "score_ci", "vs_adaptive", "vs_pd", "diverged", "seeds", "chattering")


def quote(benchmark: dict, manifest: Manifest, task: str, row: str, what: str) -> str:
    """The text of one quoted number (see the module docstring)."""
    entry = benchmark[manifest.tasks[task]][row]
    if what == "score":
        return f"{entry['score'][0]:.4g}"
    if what == "score_ci":
        return format_stat({"mean": entry["score"][0], "ci95": entry["score"][1]}, digits=4)
    if what == "vs_adaptive":
        return _relative(entry, digits=1)
    if what == "vs_pd":
        return _relative(entry, "relative_to_pd", digits=1)
    if what == "diverged":
        return f"{entry['diverged']}/{entry['episodes']}"
    if what == "seeds":
        return _seed_count(entry)
    if what == "chattering":  # N/s, two digits: 1.1e5
        mantissa, exponent = f"{entry['chattering']:.1e}".split("e")
        return f"{mantissa}e{int(exponent)}"
    raise ValueError(f"quote field must be one of {QUOTE_FIELDS}, got {what!r}")


def with_quotes(text: str, benchmark: dict, manifest: Manifest) -> str:
    """``text`` with every quoted number rewritten from the tables."""

    def one(match: re.Match) -> str:
        task, row, what, _ = match.groups()
        return f"<!--q {task} {row} {what}-->{quote(benchmark, manifest, task, row, what)}<!---->"

    return QUOTE.sub(one, text)


def with_table(text: str, table: str, markers=README_MARKERS) -> str:
    start, end = markers
    if start not in text or end not in text:
        raise SystemExit(f"aggregate: error: the README lacks the markers {start} ... {end}")
    head, rest = text.split(start, 1)
    _, tail = rest.split(end, 1)
    return f"{head}{start}\n{table}\n{end}{tail}"


# ---------------------------------------------------------------- the figure


def figure_data(benchmark: dict, manifest: Manifest) -> list[dict]:
    """The headline rows' IQM intervals, per task: what ``benchmark.png`` draws."""
    out = []
    for label, cells in headline_rows(manifest):
        for task, row in cells.items():
            if row in benchmark[task]:
                out.append(
                    {"task": task, "label": label.strip("*"), "row": row, "iqm": benchmark[task][row]["iqm_normalized"]}
                )
    return out


def draw_figure(data: list[dict], manifest: Manifest, path: Path) -> None:
    """rliable's interval plot: one bar per headline row and task, the IQM marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = list(dict.fromkeys(d["label"] for d in data))
    tasks = list(manifest.tasks.values())
    fig, axes = plt.subplots(1, len(tasks), figsize=(11, 0.45 * len(labels) + 1.2), sharey=True)
    for ax, task in zip(np.atleast_1d(axes), tasks, strict=True):
        for d in data:
            if d["task"] != task:
                continue
            y = len(labels) - 1 - labels.index(d["label"])
            point, low, high = d["iqm"]
            ax.barh(y, high - low, left=low, height=0.6, color="tab:blue", alpha=0.6)
            ax.plot([point, point], [y - 0.3, y + 0.3], color="black", lw=1.5)
            ax.text(max(high, point) + 0.01, y, f"{point:.2f}", va="center", fontsize=7)
        ax.axvline(1.0, color="gray", ls="--", lw=1)
        ax.set_xlim(0.0, 1.05 * max(1.0, max(d["iqm"][2] for d in data)))
        ax.set_title(f"{task}: {manifest.episodes} held-out episodes", fontsize=9)
        ax.set_xlabel("IQM of cost / adaptive law's (lower is better), 95% CI")
        ax.set_yticks(range(len(labels)), labels[::-1], fontsize=8)
        ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


# ---------------------------------------------------------------- main


def render(benchmark: dict, manifest: Manifest) -> dict[Path, str]:
    """Every generated text file, from the rows: ``{path: text}``."""
    readme = ROOT / "README.md"
    out = {
        RESULTS / "benchmark.md": benchmark_md(benchmark, manifest),
        RESULTS / "legacy.md": legacy_md(benchmark, manifest),
    }
    for page in PAGES_WITH_QUOTES:
        text = with_quotes(page.read_text(), benchmark, manifest)
        if page == readme:
            text = with_table(text, readme_table(benchmark, manifest))
        out[page] = text
    return out


def benchmark_json(benchmark: dict) -> str:
    """The text of ``results/benchmark.json``."""
    return json.dumps(benchmark, indent=1) + "\n"


def main() -> None:
    manifest = load()
    benchmark = aggregate(manifest)
    BENCHMARK_JSON.write_text(benchmark_json(benchmark))
    benchmark = json.loads(BENCHMARK_JSON.read_text())  # what the tests re-render from
    for path, text in render(benchmark, manifest).items():
        path.write_text(text)
    draw_figure(figure_data(benchmark, manifest), manifest, RESULTS / "benchmark.png")
    print(
        f"wrote {BENCHMARK_JSON.relative_to(ROOT)}, results/benchmark.md, results/legacy.md, results/benchmark.png, "
        "README.md's headline table and the quoted numbers"
    )


if __name__ == "__main__":
    main()
