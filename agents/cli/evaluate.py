"""Score policies on the same seeded episodes, against the paper's adaptive law.

    python evaluate.py --env RiserVessel3D-v1 --policies zero pd sgn adaptive runs/<name> \
        --episodes 10 --seed 1000 --out results/eval

Each policy (a baseline name, a ``train.py`` run directory or an SB3 model zip in one) runs ``--episodes`` episodes
seeded ``seed, seed + 1, ...`` in one batched env. Prints a table of means with 95%
confidence intervals and each policy's score relative to the adaptive law (paired on the
same seeds); writes ``episodes.csv``, ``summary.json``, ``summary.md`` and the plots
``scores.png`` (score bars) and ``traces.png`` (top displacement and forces, first episode).
Metrics are defined in :mod:`agents.evaluation`.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from pathlib import Path

REFERENCE = "adaptive"
#: What evaluate.py scores when no policy is given.
DEFAULT_POLICIES = ("zero", "pd", "sgn", "adaptive")


def parse_args(argv=None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="RiserVessel3D-v1", help="registered task id")
    parser.add_argument(
        "policy",
        nargs="*",
        help="policies, as for --policies (evaluate.py runs/x is evaluate.py --policies runs/x); "
        "both may be given, positional ones first",
    )
    parser.add_argument(
        "--policies",
        nargs="+",
        default=None,
        help="baseline names (zero, pd, sgn, adaptive, adaptive_pd, lqg, adaptive_kf, sgn_kf, pd_kf), "
        "train.py run directories and/or SB3 model zips in them (e.g. runs/x/final_model.zip); "
        f"default, with no positional policy either: {' '.join(DEFAULT_POLICIES)}",
    )
    parser.add_argument("--episodes", type=int, default=10, help="episodes per policy (default: 10)")
    parser.add_argument("--seed", type=int, default=1000, help="seed of the first episode (default: 1000)")
    parser.add_argument("--out", default="runs/eval", help="output directory (default: runs/eval)")
    parser.add_argument(
        "--trace", nargs="*", default=None, help="policies whose time traces are plotted (default: all)"
    )
    parser.add_argument("--env-kwargs", default="{}", help="JSON dict of env keyword arguments")
    parser.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    args = parser.parse_args(argv)
    given = [*args.policy, *(args.policies or [])]
    args.policies = list(dict.fromkeys(given)) if given else list(DEFAULT_POLICIES)
    del args.policy
    return args


def _fail(message: str) -> None:
    print(f"evaluate.py: error: {message}", file=sys.stderr)
    raise SystemExit(2)


def _label(name: str) -> str:
    path = Path(name)
    if path.suffix == ".zip":  # <run>/<model>
        return f"{path.parent.name}/{path.stem}"
    return path.name if path.is_dir() else name


def evaluate(args: argparse.Namespace) -> dict:
    from agents.checkpoints import atomic_write_text
    from agents.cli import parse_env_kwargs
    from agents.evaluation import METRICS, run_episodes, summarize
    from agents.factory import POLICY_NAMES, check_env_id, load_policy, model_files

    # every check before any work
    try:
        check_env_id(args.env)
        env_kwargs = parse_env_kwargs(args.env_kwargs)
    except ValueError as error:
        _fail(str(error))
    if args.episodes < 2:
        _fail(f"--episodes must be >= 2 (for a confidence interval), got {args.episodes}")
    for name in args.policies:
        if name not in POLICY_NAMES and not (Path(name) / "apg.json").is_file():
            try:
                check_model_file(model_files(name)[1])
            except ValueError as error:
                _fail(f"policy {name!r}: {error}")
    names = list(dict.fromkeys([*args.policies, REFERENCE]))  # the reference is always scored
    out = Path(args.out)
    try:  # a read-only or impossible --out fails now, not after the episodes are computed
        out.mkdir(parents=True, exist_ok=True)
        atomic_write_text(out / ".writable", "")
        (out / ".writable").unlink()
    except OSError as error:
        _fail(f"cannot write --out {out}: {error}")

    results, traces, walls = {}, {}, {}
    for name in names:
        start = time.perf_counter()
        try:
            policy, venv = load_policy(name, args.env, args.episodes, env_kwargs)
            metrics, trace = run_episodes(policy, venv, args.seed)
        except Exception as error:  # a model that fails to load: keep what was scored so far
            write_episodes(out / "episodes.csv", results, args.seed)
            _fail(
                f"policy {name!r} failed ({type(error).__name__}: {error}); the {len(results)} policies scored "
                f"before it are in {out / 'episodes.csv'}"
            )
        venv.close()
        walls[name] = time.perf_counter() - start
        results[name], traces[name] = metrics, trace
        write_episodes(out / "episodes.csv", results, args.seed)  # as it goes

    reference = results[REFERENCE]["score"]
    summary = {
        "env": args.env,
        "episodes": args.episodes,
        "seeds": [args.seed, args.seed + args.episodes - 1],
        "env_kwargs": env_kwargs,
        "policies": {},
    }
    for name in names:
        entry = {metric: summarize(results[name][metric]) for metric in METRICS}
        entry["relative_score"] = summarize(results[name]["score"] / reference - 1.0)
        entry["wall_s"] = walls[name]
        summary["policies"][_label(name)] = entry

    atomic_write_text(out / "summary.json", json.dumps(summary, indent=1))
    table = markdown_table(summary)
    atomic_write_text(out / "summary.md", table + "\n")
    print(table)
    if not args.no_plots:
        plot(summary, {_label(n): traces[n] for n in names if args.trace is None or n in args.trace}, out)
    print(
        f"\nwrote {out}/episodes.csv, summary.json, summary.md" + ("" if args.no_plots else ", scores.png, traces.png")
    )
    return summary


def check_model_file(path: Path) -> None:
    """A model zip is readable (its CRCs match); checked before any work, so that a corrupt
    model fails at once instead of after the other policies' episodes."""
    import zipfile

    try:
        with zipfile.ZipFile(path) as archive:
            bad = archive.testzip()
            names = archive.namelist()
    except (OSError, zipfile.BadZipFile) as error:
        raise ValueError(f"{path} is not a readable model zip ({error})") from None
    if "data" not in names:  # a cut-short SB3 zip can still read as the torch zip nested in it
        raise ValueError(f"{path} is not a readable model zip (no SB3 'data' entry)")
    if bad is not None:
        raise ValueError(f"{path} is corrupt (the CRC of {bad} does not match)")


def write_episodes(path: Path, results: dict, seed: int) -> None:
    """Every scored policy's per-episode metrics as CSV (written atomically)."""
    import io

    from agents.checkpoints import atomic_write_text
    from agents.evaluation import METRICS

    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(["policy", "seed", *METRICS])
    for name, metrics in results.items():
        for k in range(len(metrics["score"])):
            writer.writerow([_label(name), seed + k, *(f"{metrics[m][k]:.8g}" for m in METRICS)])
    atomic_write_text(path, buffer.getvalue())


def markdown_table(summary: dict) -> str:
    from agents.reporting import format_percent, format_stat

    header = (
        "| policy | score (lower is better) | vs adaptive | RMS disp. [m] | max disp. [m] | max top angle [deg] "
        "| control energy [N²s] | chattering [N/s] | diverged |"
    )
    lines = [
        f"Env `{summary['env']}`, {summary['episodes']} episodes, seeds {summary['seeds'][0]}-{summary['seeds'][1]}; "
        "mean ± 95% CI half-width.",
        "",
        header,
        "|" + "---|" * 9,
    ]
    for name, e in summary["policies"].items():
        rel = e["relative_score"]
        rel_text = format_percent(rel["mean"], rel["ci95"]) if name != REFERENCE else "reference"
        cells = [
            format_stat(e[m])
            for m in ("rms_displacement", "max_displacement", "max_top_angle", "control_energy", "chattering")
        ]
        diverged = int(round(e["diverged"]["mean"] * e["diverged"]["n"]))
        lines.append(f"| {name} | {format_stat(e['score'])} | {rel_text} | {' | '.join(cells)} | {diverged} |")
    return "\n".join(lines)


def plot(summary: dict, traces: dict, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(summary["policies"])
    means = [summary["policies"][n]["score"]["mean"] for n in names]
    errors = [summary["policies"][n]["score"]["ci95"] for n in names]
    fig, ax = plt.subplots(figsize=(1.2 * len(names) + 3, 3.5), dpi=100)
    ax.bar(
        names,
        means,
        yerr=errors,
        capsize=4,
        color=["tab:orange" if n == REFERENCE else "tab:blue" for n in names],
    )
    ax.set_ylabel("episode cost (lower is better)")
    ax.set_title(f"{summary['env']}: {summary['episodes']} episodes, 95% CI")
    ax.tick_params(axis="x", rotation=20)
    fig.tight_layout()
    fig.savefig(out / "scores.png")
    plt.close(fig)

    fig, axes = plt.subplots(2, 3, figsize=(13, 6), dpi=100, sharex=True)
    for name, trace in traces.items():
        for axis in range(3):
            axes[0, axis].plot(trace.time, trace.top_displacement[:, axis], label=name, lw=1)
            axes[1, axis].plot(trace.time, trace.force[:, axis] / 1e6, label=name, lw=1)
    for axis, letter in enumerate("pqr"):
        axes[0, axis].set_title(f"top displacement {letter}(l, t) [m]")
        axes[1, axis].set_title(f"force {'uvw'[axis]} [MN]")
        axes[1, axis].set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "traces.png")
    plt.close(fig)


def main(argv=None) -> None:
    from riser_gym.extras import MissingExtra, require

    args = parse_args(argv)
    try:
        require("rl", what="evaluate.py")
    except MissingExtra as error:
        _fail(str(error))
    evaluate(args)


if __name__ == "__main__":
    main()
