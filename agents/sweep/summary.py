"""What a trial's files say (done, attempts, scores) and the sweep's summary tables."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

from agents.reporting import format_percent
from agents.rundir import CHECKPOINTS, EVALUATION_DIR, FINAL_MODEL, SUMMARY, TRAIN_LOG
from agents.sweep.trials import _format_value

REFERENCE = "adaptive"
_ATTEMPT = "=== sweep attempt "


def is_done(run_dir: Path) -> bool:
    return (run_dir / EVALUATION_DIR / SUMMARY).is_file()


def _training_done(run_dir: Path) -> bool:
    return (run_dir / SUMMARY).is_file() and (run_dir / FINAL_MODEL).is_file()


def _attempts(log: Path) -> int:
    if not log.is_file():
        return 0
    return sum(line.startswith(_ATTEMPT) for line in log.read_text(errors="replace").splitlines())


def trial_row(
    trial: dict, ran: bool | None = None, wall_s: float | None = None, status: str | None = None, error: str = ""
) -> dict:
    """A trial's summary row, read from its files."""
    run_dir = Path(trial["dir"])
    row = {
        "trial": trial["name"],
        "status": status or ("done" if is_done(run_dir) else "pending"),
        **{k: _format_value(v) for k, v in trial["params"].items()},
        "attempts": _attempts(run_dir / TRAIN_LOG),
        "timesteps": "",
        "score": math.nan,
        "score_ci95": math.nan,
        "adaptive_score": math.nan,
        "relative_score": math.nan,
        "relative_ci95": math.nan,
        "wall_s": "" if wall_s is None else f"{wall_s:.0f}",
        "error": error,
    }
    if ran is False and row["status"] == "done":
        row["status"] = "done (earlier)"
    summary = _read(run_dir / SUMMARY)
    if summary is not None:
        row["timesteps"] = summary.get("timesteps", "")
    elif (run_dir / CHECKPOINTS).is_dir():
        from agents.checkpoints import newest_complete

        newest, _ = newest_complete(run_dir / CHECKPOINTS)
        row["timesteps"] = f"{newest.steps} (checkpoint)" if newest is not None else ""
    evaluation = _read(run_dir / EVALUATION_DIR / SUMMARY)
    policies = evaluation.get("policies") if evaluation is not None else None
    if evaluation is not None and not (
        isinstance(policies, dict) and isinstance(policies.get(trial["name"]), dict) and REFERENCE in policies
    ):
        row["error"] = row["error"] or f"{run_dir / EVALUATION_DIR / SUMMARY} has no scores of {trial['name']}"
    elif evaluation is not None:
        agent = policies[trial["name"]]
        row.update(
            score=agent["score"]["mean"],
            score_ci95=agent["score"]["ci95"],
            adaptive_score=policies[REFERENCE]["score"]["mean"],
            relative_score=agent["relative_score"]["mean"],
            relative_ci95=agent["relative_score"]["ci95"],
        )
    return row


def _read(path: Path) -> dict | None:
    """The JSON object in ``path``, or ``None`` if there is none (absent, damaged, not an object):
    a row reports what the files hold and never fails on them."""
    try:
        document = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return document if isinstance(document, dict) else None


def _num(value: float, digits: int = 4) -> str:
    return "" if not isinstance(value, float) or math.isnan(value) else f"{value:.{digits}g}"


MD_COLUMNS = ["trial", "status", "attempts", "timesteps", "score", "adaptive", "vs adaptive"]


def markdown_row(row: dict) -> str:
    cells = [
        row["trial"],
        row["status"] + (f": {row['error']}" if row["error"] else ""),
        str(row["attempts"]),
        str(row["timesteps"]),
        _num(row["score"]) + (f" ± {_num(row['score_ci95'], 2)}" if _num(row["score_ci95"]) else ""),
        _num(row["adaptive_score"]),
        format_percent(row["relative_score"], row["relative_ci95"]),
    ]
    return "| " + " | ".join(cells) + " |"


def markdown_header() -> str:
    return "| " + " | ".join(MD_COLUMNS) + " |\n|" + "---|" * len(MD_COLUMNS)


def _aggregate(rows: list[dict], grid_keys: list[str]) -> list[str]:
    """Mean over seeds of each other grid point: the score, and the score relative to the
    adaptive law (mean of the per-seed paired ratios), with a 95% CI across seeds."""
    from agents.reporting import summarize

    keys = [k for k in grid_keys if k != "seed"]
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault(tuple(row[k] for k in keys), []).append(row)
    lines = ["| " + " | ".join([*keys, "seeds done", "score", "vs adaptive"]) + " |", "|" + "---|" * (len(keys) + 3)]
    for group, members in groups.items():
        done = [r for r in members if not math.isnan(r["score"])]
        if done:
            score, rel = summarize([r["score"] for r in done]), summarize([r["relative_score"] for r in done])
            score_text = _num(score["mean"]) + (f" ± {_num(score['ci95'], 2)}" if _num(score["ci95"]) else "")
            rel_text = format_percent(rel["mean"], rel["ci95"])
        else:
            score_text = rel_text = ""
        lines.append("| " + " | ".join([*group, f"{len(done)}/{len(members)}", score_text, rel_text]) + " |")
    return lines


def write_summary(rows: list[dict], sweep_out: Path, spec: dict) -> str:
    """Write ``summary.csv`` and ``summary.md`` of the sweep; return the markdown."""
    sweep_out.mkdir(parents=True, exist_ok=True)
    columns = list(dict.fromkeys(k for row in rows for k in row))
    with open(sweep_out / "summary.csv.tmp", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (_num(v, 8) if isinstance(v, float) else v) for k, v in row.items()})
    (sweep_out / "summary.csv.tmp").replace(sweep_out / "summary.csv")
    ev = rows and spec.get("evaluate", {})
    lines = [
        f"# Sweep `{spec['name']}`",
        "",
        f"Score: mean episode cost of the trial's agent (lower is better) on {ev.get('episodes', 20)} held-out "
        f"episodes, seeds from {ev.get('seed', 20000)}, ± 95% CI; vs adaptive: the mean of the per-episode "
        "ratio to the adaptive law's score on the same seeds, minus 1.",
        "",
        markdown_header(),
        *(markdown_row(r) for r in rows),
    ]
    grid_keys = list(spec.get("grid", {}))
    if "seed" in grid_keys and len(spec["grid"]["seed"]) > 1:
        lines += ["", "## Over seeds", "", *_aggregate(rows, grid_keys)]
    text = "\n".join(lines) + "\n"
    (sweep_out / "summary.md.tmp").write_text(text)
    (sweep_out / "summary.md.tmp").replace(sweep_out / "summary.md")
    return text
