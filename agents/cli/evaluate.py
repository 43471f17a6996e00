"""Score policies on the same seeded episodes, against the paper's adaptive law.

    python evaluate.py --env RiserVessel3D-v1 --policies zero pd sgn adaptive runs/<name> \
        --out results/eval

Each policy (a baseline name, a ``train.py`` run directory or an SB3 model zip in one) runs ``--episodes`` episodes
seeded ``seed, seed + 1, ...`` in one batched env: by default the protocol's held-out test seeds and, on a suite
task, its test split (``--split``, riser_gym.protocol); a task that draws nothing at random (the nominal task) runs
one episode per policy, since every episode of it is the same. Prints a table of means with 95%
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

from baselines.registry import BASELINE_NAMES, DEFAULT_POLICIES, REFERENCE  # the standard library only
from riser_gym.protocol import REPORTED_SPLIT, TEST_EPISODES, TEST_SEED
from riser_gym.scenarios import SPLITS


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
        help=f"baseline names ({', '.join(BASELINE_NAMES)}), "
        "train.py run directories and/or SB3 model zips in them (e.g. runs/x/final_model.zip); "
        f"default, with no positional policy either: {' '.join(DEFAULT_POLICIES)}",
    )
    parser.add_argument(
        "--episodes",
        type=int,
        default=None,
        help=f"episodes per policy (default: {TEST_EPISODES}; one on a task that draws nothing at random, such as "
        "the nominal task, whose episodes are all the same)",
    )
    parser.add_argument(
        "--split",
        choices=SPLITS,
        default=None,
        help=f"a suite task's conditions: {REPORTED_SPLIT} (the default: its held-out conditions, which every "
        "reported number is scored on) or train (its training conditions, on the same seeds); the base tasks have "
        "one condition set. Printed in the table's header, recorded in summary.json and episodes.csv",
    )
    parser.add_argument(
        "--seed",
        type=int,
        default=TEST_SEED,
        help=f"seed of the first episode (default: {TEST_SEED}, the held-out test seeds of riser_gym.protocol; "
        "with the test split of a suite task, the held-out episodes)",
    )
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


#: Episodes of one evaluation at most (one batched env holds them all), and the seeds' range
#: (Gymnasium's seeds are non-negative; the last episode's seed stays below 2**32).
MAX_EPISODES = 10_000
MAX_SEED = 2**32 - 1
#: The outputs (written to temporary files and renamed into place together at the end); while the
#: policies are scored, what is done so far is in :data:`PARTIAL`.
EPISODES, SUMMARY_JSON, SUMMARY_MD, SCORES_PNG, TRACES_PNG = (
    "episodes.csv",
    "summary.json",
    "summary.md",
    "scores.png",
    "traces.png",
)
PARTIAL = "episodes.partial.csv"


def _label(name: str) -> str:
    path = Path(name)
    if path.suffix == ".zip":  # <run>/<model>
        return f"{path.parent.name}/{path.stem}"
    return path.name if path.is_dir() else name


def unique_labels(names: list[str]) -> tuple[dict[str, str], list[str]]:
    """Each policy's label in the tables (:func:`_label`), made unique: policies whose labels
    collide (``runs/ref`` and ``runs2/ref``) are labelled by as much of their path as tells them
    apart (``#2``, ``#3`` appended if nothing does); returns the labels and a note per renamed one."""
    labels = {name: _label(name) for name in names}
    notes = []
    for label in sorted(set(labels.values())):
        same = [name for name in names if labels[name] == label]
        if len(same) < 2:
            continue
        parts = {name: Path(name).resolve().with_suffix("").parts for name in same}
        depth = 1
        while depth < max(len(p) for p in parts.values()):
            tails = {name: "/".join(parts[name][-depth:]) for name in same}
            if len(set(tails.values())) == len(same):
                break
            depth += 1
        tails = {name: "/".join(parts[name][-depth:]) for name in same}
        if len(set(tails.values())) < len(same):
            tails = {name: f"{label}#{k + 1}" for k, name in enumerate(same)}
        for name in same:
            labels[name] = tails[name]
            notes.append(f"policy {name} labelled {tails[name]} (its name {label} is not unique)")
    return labels, notes


def check_arguments(args: argparse.Namespace) -> tuple[dict, list[str], dict, list[str]]:
    """Every check of the command before any file is opened: ``(task_kwargs, names, labels,
    notes)``, the task's kwargs with the split scored (``args.split`` and ``args.episodes``
    resolved in place: :func:`riser_gym.protocol.evaluation_split`, :func:`episodes_of`); a
    one-line error naming the argument otherwise."""
    from agents.cli import parse_env_kwargs
    from agents.factory import POLICY_NAMES, check_env_id, check_task_kwargs, model_files, read_run_config
    from riser_gym.protocol import evaluation_split

    try:
        check_env_id(args.env)
    except ValueError as error:
        _fail(str(error))
    try:
        env_kwargs = parse_env_kwargs(args.env_kwargs)
    except ValueError as error:
        _fail(str(error))
    if "split" in env_kwargs:
        _fail(f"--env-kwargs: the split is --split's (one of {list(SPLITS)}), got split={env_kwargs['split']!r}")
    try:
        args.split = evaluation_split(args.env, args.split)
    except ValueError as error:
        _fail(f"--split: {error}")
    split_kwargs = {} if args.split is None else {"split": args.split}
    try:
        check_task_kwargs(args.env, {**env_kwargs, **split_kwargs})
    except ValueError as error:
        _fail(f"--env-kwargs: {error}")
    names = list(dict.fromkeys([*args.policies, REFERENCE]))  # the reference is always scored
    notes, scored_kwargs = [], [env_kwargs]
    for name in names:
        if name in POLICY_NAMES:
            continue
        if (Path(name) / "apg.json").is_file():  # a policy trained through the model (agents/apg.py)
            try:
                check_apg_policy(Path(name))
            except ValueError as error:
                _fail(f"policy {name!r}: {error}")
            continue
        try:
            run_dir, model_path, _ = model_files(name)
            check_model_file(model_path)
            config = read_run_config(run_dir)
            merged = {**(config.get("env_kwargs") or {}), **env_kwargs}
            check_task_kwargs(args.env, {**merged, **split_kwargs})
        except ValueError as error:
            _fail(f"policy {name!r}: {error}")
        scored_kwargs.append(merged)
        trained = (config["env"], config.get("env_kwargs") or {})
        if (trained[0], _but_split(trained[1])) != (args.env, _but_split(merged)):  # the test split is the protocol
            notes.append(
                f"policy {name} was trained on {config['env']} with env kwargs "
                f"{json.dumps(config.get('env_kwargs') or {}, sort_keys=True)} and is scored on {args.env} with "
                f"{json.dumps(merged, sort_keys=True)}"
            )
    args.episodes, note = episodes_of(args, scored_kwargs, split_kwargs)
    if note:
        notes.append(note)
    if args.trace is not None:
        unknown = [name for name in args.trace if name not in names]
        if unknown:
            _fail(f"--trace {' '.join(unknown)}: not among --policies {' '.join(names)}")
    labels, renamed = unique_labels(names)
    return {**env_kwargs, **split_kwargs}, names, labels, renamed + notes


def _but_split(kwargs: dict) -> dict:
    return {key: value for key, value in kwargs.items() if key != "split"}


def episodes_of(args: argparse.Namespace, scored_kwargs: list[dict], split_kwargs: dict) -> tuple[int, str | None]:
    """``(episodes, note)``: ``--episodes`` checked against its range, or by default
    :data:`TEST_EPISODES`, and one where no policy's task draws anything at random
    (:attr:`riser_gym.envs.task.TaskConfig.random_draws`): every episode of it is the same for
    the deterministic policies evaluated, so a second would repeat the first (and an interval
    over copies says nothing). One episode is refused on a task that draws (no interval)."""
    from agents.factory import task_config

    configs = [task_config(args.env, {**kwargs, **split_kwargs}) for kwargs in scored_kwargs]
    draws = sorted({draw for config in configs for draw in config.random_draws})
    episodes, note = args.episodes, None
    if episodes is None:
        episodes = TEST_EPISODES if draws else 1
        if not draws:
            note = f"{args.env} draws nothing at random: every episode is the same, so each policy runs one episode"
    low = 2 if draws else 1
    if not low <= episodes <= MAX_EPISODES:
        why = f"two for an interval: the task draws its {', '.join(draws)}" if draws else "the task draws nothing"
        _fail(f"--episodes must be in [{low}, {MAX_EPISODES}] ({why}), got {episodes}")
    if not 0 <= args.seed <= MAX_SEED - episodes + 1:
        _fail(f"--seed must be in [0, {MAX_SEED - episodes + 1}] (with {episodes} episodes), got {args.seed}")
    return episodes, note


def evaluate(args: argparse.Namespace) -> dict:
    from agents.checkpoints import atomic_write_text
    from agents.evaluation import METRICS, run_episodes, summarize
    from agents.factory import load_policy

    env_kwargs, names, labels, notes = check_arguments(args)  # every check before any file is opened
    out = Path(args.out)
    try:  # a read-only or impossible --out fails now, not after the episodes are computed
        out.mkdir(parents=True, exist_ok=True)
        atomic_write_text(out / ".writable", "")
        (out / ".writable").unlink()
    except OSError as error:
        _fail(f"cannot write --out {out}: {error}")
    for note in notes:
        print(f"note: {note}")

    results, traces, walls = {}, {}, {}
    for name in names:
        start = time.perf_counter()
        try:
            policy, venv = load_policy(name, args.env, args.episodes, env_kwargs)
            metrics, trace = run_episodes(policy, venv, args.seed)
        except Exception as error:  # a model that fails to load: keep what was scored so far
            write_episodes(out / PARTIAL, results, args.seed, labels, args.split)
            _fail(
                f"policy {name!r} failed ({type(error).__name__}: {error}); the {len(results)} policies scored "
                f"before it are in {out / PARTIAL} (an earlier evaluation in {out} is left as it was)"
            )
        venv.close()
        walls[name] = time.perf_counter() - start
        results[name], traces[name] = metrics, trace
        write_episodes(out / PARTIAL, results, args.seed, labels, args.split)  # as it goes

    reference = results[REFERENCE]["score"]
    summary = {
        "env": args.env,
        "split": args.split,
        "episodes": args.episodes,
        "seeds": [args.seed, args.seed + args.episodes - 1],
        "env_kwargs": _but_split(env_kwargs),
        "policies": {},
    }
    if notes:
        summary["notes"] = notes
    for name in names:
        entry = {metric: summarize(results[name][metric]) for metric in METRICS}
        entry["relative_score"] = summarize(results[name]["score"] / reference - 1.0)
        entry["wall_s"] = walls[name]
        summary["policies"][labels[name]] = entry

    table = markdown_table(summary)
    write_outputs(out, summary, table, results, traces, labels, args)
    print(table)
    print(
        f"\nwrote {out}/episodes.csv, summary.json, summary.md" + ("" if args.no_plots else ", scores.png, traces.png")
    )
    return summary


def write_outputs(out: Path, summary: dict, table: str, results: dict, traces: dict, labels: dict, args) -> None:
    """Every output into a temporary file first, then all renamed into place (``summary.json``
    last): a failure before the renames leaves an earlier evaluation in ``out`` whole."""
    import os

    from agents.checkpoints import fsync_directory

    staged = {}

    def stage(name: str) -> Path:
        staged[name] = out / f".tmp-{os.getpid()}-{name}"
        return staged[name]

    try:
        write_episodes(stage(EPISODES), results, args.seed, labels, args.split)
        stage(SUMMARY_MD).write_text(table + "\n")
        if not args.no_plots:
            chosen = {labels[n]: traces[n] for n in results if args.trace is None or n in args.trace}
            plot(summary, chosen, stage(SCORES_PNG), stage(TRACES_PNG))
        stage(SUMMARY_JSON).write_text(json.dumps(summary, indent=1))
        for path in staged.values():
            with open(path, "rb+") as handle:
                os.fsync(handle.fileno())
        for name in [n for n in staged if n != SUMMARY_JSON] + [SUMMARY_JSON]:
            os.replace(staged[name], out / name)
    finally:
        for path in staged.values():
            path.unlink(missing_ok=True)
    (out / PARTIAL).unlink(missing_ok=True)
    fsync_directory(out)


def check_apg_policy(run_dir: Path) -> None:
    """An APG policy's files read as one: ``apg.json`` an object whose ``hidden`` lists the layer
    sizes, and ``apg.pt`` beside it (checked before any work, like a model zip)."""
    from agents.rundir import read_json

    config = read_json(run_dir / "apg.json", "an APG policy's config (JSON)")
    hidden = config.get("hidden") if isinstance(config, dict) else None
    if not (
        isinstance(hidden, list) and all(isinstance(h, int) and not isinstance(h, bool) and h >= 1 for h in hidden)
    ):
        raise ValueError(f"{run_dir / 'apg.json'}: field 'hidden' must be a list of layer sizes >= 1, got {hidden!r}")
    if not (run_dir / "apg.pt").is_file():
        raise ValueError(f"{run_dir} has no apg.pt beside its apg.json")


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


def write_episodes(path: Path, results: dict, seed: int, labels: dict | None = None, split: str | None = None) -> None:
    """Every scored policy's per-episode metrics as CSV (written atomically); with a suite task's
    ``split``, a last column names it on every row (a base task's file has none)."""
    import io

    from agents.checkpoints import atomic_write_text
    from agents.evaluation import METRICS

    buffer = io.StringIO()
    writer = csv.writer(buffer)
    split_column = [] if split is None else [split]
    writer.writerow(["policy", "seed", *METRICS, *(["split"] if split_column else [])])
    for name, metrics in results.items():
        for k in range(len(metrics["score"])):
            label = labels[name] if labels else _label(name)
            writer.writerow([label, seed + k, *(f"{metrics[m][k]:.8g}" for m in METRICS), *split_column])
    atomic_write_text(path, buffer.getvalue())


def markdown_table(summary: dict) -> str:
    from agents.reporting import format_percent, format_stat

    header = (
        "| policy | score (lower is better) | vs adaptive | RMS disp. [m] | max disp. [m] | max top angle [deg] "
        "| control energy [N²s] | chattering [N/s] | diverged |"
    )
    split = summary.get("split")
    first, last = summary["seeds"]
    where = f"Env `{summary['env']}`" + (f", {split} split" if split else "")
    if summary["episodes"] == 1:  # a task that draws nothing at random: the one episode is every episode
        episodes = f"1 episode, seed {first} (the task draws nothing at random: every episode is the same)."
    else:
        episodes = f"{summary['episodes']} episodes, seeds {first}-{last}; mean ± 95% CI half-width."
    lines = [
        f"{where}, {episodes}",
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


def plot(summary: dict, traces: dict, scores_path: Path, traces_path: Path) -> None:
    import matplotlib
    import numpy as np

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(summary["policies"])
    means = [summary["policies"][n]["score"]["mean"] for n in names]
    errors = [np.nan_to_num(summary["policies"][n]["score"]["ci95"]) for n in names]  # NaN: one episode
    fig, ax = plt.subplots(figsize=(1.2 * len(names) + 3, 3.5), dpi=100)
    ax.bar(
        names,
        means,
        yerr=errors,
        capsize=4,
        color=["tab:orange" if n == REFERENCE else "tab:blue" for n in names],
    )
    ax.set_ylabel("episode cost (lower is better)")
    split = f" ({summary['split']} split)" if summary.get("split") else ""
    interval = ", 95% CI" if summary["episodes"] > 1 else ""
    ax.set_title(f"{summary['env']}{split}: {summary['episodes']} episodes{interval}")
    ax.tick_params(axis="x", rotation=20)
    fig.tight_layout()
    fig.savefig(scores_path, format="png")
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
    fig.savefig(traces_path, format="png")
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
