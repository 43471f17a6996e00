"""Run a sweep file on Ray: a grid of train.py + evaluate.py trials, or a Ray Tune search.

    python sweep.py sweeps/results.yaml                      # local Ray, one trial per core
    python sweep.py sweeps/results.yaml --address auto       # an existing Ray cluster
    python sweep.py sweeps/residual_search.yaml              # Ray Tune search (the file has `search:`)
    python sweep.py sweeps/results.yaml --list               # the trials, their commands and state

Rerun the same command after an interruption: finished trials are kept, the others resume
from their last checkpoint. Needs the extra: ``pip install -e ".[distributed]"``. The file
format and the fault-tolerance rules are in :mod:`agents.sweep` and docs/sweeps.md.
"""

from __future__ import annotations

import argparse
import shlex
import sys


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("spec", help="sweep file (YAML)")
    parser.add_argument(
        "--out", default=None, help="sweep directory (default: the file's `out`, else runs/sweeps/<name>)"
    )
    parser.add_argument("--address", default=None, help="address of a running Ray cluster (default: start Ray here)")
    parser.add_argument("--num-cpus", type=int, default=None, help="CPUs of the local Ray (default: all cores)")
    parser.add_argument("--list", action="store_true", help="print the trials and their state, run nothing")
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> None:
    from riser_gym.extras import MissingExtra, require

    args = parse_args(argv)
    try:
        require("distributed", "rl", what="sweep.py")
    except MissingExtra as error:
        print(f"sweep.py: error: {error}", file=sys.stderr)
        raise SystemExit(2) from None
    try:
        from agents.sweep import SpecError, expand_trials, load_spec, run_search, run_sweep, train_argv, trial_row
    except ImportError as error:  # ray or yaml missing
        print(f'sweep.py: error: {error}; install the extra: pip install -e ".[distributed]"', file=sys.stderr)
        raise SystemExit(2) from None
    try:
        spec = load_spec(args.spec)
        if args.list:
            for trial in expand_trials(spec, args.out):
                row = trial_row(trial, ran=False)
                print(
                    f"{trial['name']}: {row['status']}, {row['timesteps'] or 0} steps\n"
                    f"  python train.py {shlex.join(train_argv(trial['train'], trial['hp'], trial['dir']))}"
                )
            return
        if "search" in spec:
            run_search(spec, args.out, args.address, args.num_cpus)
        else:
            rows = run_sweep(spec, args.out, args.address, args.num_cpus)
            failed = [r["trial"] for r in rows if r["status"] not in ("done", "done (earlier)")]
            if failed:
                print(f"sweep.py: {len(failed)} trials not done: {', '.join(failed)}; rerun to retry", file=sys.stderr)
                raise SystemExit(1)
    except SpecError as error:
        print(f"sweep.py: error: {error}", file=sys.stderr)
        raise SystemExit(2) from None
    except KeyboardInterrupt:  # the trials were cancelled and the summary written: rerun to continue
        raise SystemExit(130) from None


if __name__ == "__main__":
    main()
