"""A Ray Tune search over a sweep file's ``search.space``."""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from pathlib import Path

from agents.sweep.runner import _error_text, init_ray, run_trial
from agents.sweep.summary import trial_row, write_summary
from agents.sweep.trials import _validate_evaluate, _validate_train, make_trial, sweep_out_dir, trial_name


def _tune_space(spec: dict) -> dict:
    from ray import tune

    build = {"uniform": tune.uniform, "loguniform": tune.loguniform, "randint": tune.randint}
    space = {}
    for key, dist in spec["search"]["space"].items():
        ((kind, args),) = dist.items()
        space[key] = tune.choice(args) if kind == "choice" else build[kind](*args)
    for key, values in spec.get("grid", {}).items():
        space[key] = tune.grid_search(values)
    return space


def _search_trial(spec: dict, config: dict, sweep_out: Path) -> dict:
    """A search trial: grid keys first (readable), then a hash of the exact sampled values."""
    params = {k: config[k] for k in spec.get("grid", {})}
    params.update({k: config[k] for k in spec["search"]["space"]})
    digest = hashlib.sha1(json.dumps(params, sort_keys=True).encode()).hexdigest()[:8]
    grid_part = trial_name({k: config[k] for k in spec.get("grid", {})})
    return make_trial(spec, params, sweep_out / "trials", name=f"{grid_part}_{digest}" if grid_part else digest)


def _search_trainable(config: dict, spec: dict, sweep_out: str) -> None:
    from ray import tune

    trial = _search_trial(spec, config, Path(sweep_out))
    row = run_trial(trial, threads=spec.get("ray", {}).get("cpus_per_trial", 1))
    tune.report(
        {
            "score": row["score"],
            "relative_score": row["relative_score"],
            "adaptive_score": row["adaptive_score"],
            "trial": trial["name"],
        }
    )


def run_search(
    spec: dict, out: str | Path | None = None, address: str | None = None, num_cpus: int | None = None, echo=print
) -> dict:
    """Ray Tune search over ``spec['search']['space']`` (random search, seeded), for each point
    of the grid; write ``best_config.json`` (one entry per grid point) and the summary table.

    Each Tune trial is a sweep trial (train, then evaluate on the file's seeds) in
    ``<sweep_out>/trials/<name>``, so a Tune restart (``max_failures``) resumes from its
    checkpoint and a finished trial is not rerun; an interrupted search is restored from
    ``<sweep_out>/tune``."""
    from ray import tune
    from ray.tune.search.basic_variant import BasicVariantGenerator

    sweep_out = sweep_out_dir(spec, out)
    sweep_out.mkdir(parents=True, exist_ok=True)
    search = spec["search"]
    metric = search.get("metric", "score")
    for values in itertools.product(*spec.get("grid", {}).values()):  # every check before any work
        config = dict(zip(spec.get("grid", {}), values, strict=True))
        config.update({k: _first(d) for k, d in search["space"].items()})
        trial = _search_trial(spec, config, sweep_out)
        _validate_train(trial["train"], trial["hp"], trial["name"])
        _validate_evaluate(trial)
    started = init_ray(address, num_cpus)
    ray_opts = spec.get("ray", {})
    trainable = tune.with_resources(
        tune.with_parameters(_search_trainable, spec=spec, sweep_out=str(sweep_out)),
        {"cpu": ray_opts.get("cpus_per_trial", 1)},
    )
    experiment = sweep_out / "tune" / "search"
    try:
        if tune.Tuner.can_restore(experiment):
            echo(f"search {spec['name']}: restoring {experiment}")
            tuner = tune.Tuner.restore(str(experiment), trainable, resume_errored=True)
        else:
            tuner = tune.Tuner(
                trainable,
                param_space=_tune_space(spec),
                tune_config=tune.TuneConfig(
                    metric=metric,
                    mode="min",
                    num_samples=search.get("num_samples", 4),
                    search_alg=BasicVariantGenerator(random_state=search.get("seed", 0)),
                ),
                run_config=tune.RunConfig(
                    name="search",
                    storage_path=str(sweep_out / "tune"),
                    failure_config=tune.FailureConfig(max_failures=ray_opts.get("max_retries", 3)),
                    verbose=1,
                ),
            )
        results = tuner.fit()
    finally:
        if started:
            import ray

            ray.shutdown()
    rows, best = [], {}
    grid_keys = list(spec.get("grid", {}))
    for result in results:
        trial = _search_trial(spec, result.config, sweep_out)
        error = "" if result.error is None else _error_text(result.error)
        rows.append(trial_row(trial, status="failed" if error else None, error=error))
        value = (result.metrics or {}).get(metric, math.nan)
        if error or not isinstance(value, float) or math.isnan(value):
            continue
        group = tuple(result.config[k] for k in grid_keys)
        # ties (e.g. residual agents still at their zero-initialised start) go to the first trial
        # by name, so that a restored search picks the same best config whatever the result order
        if group not in best or (value, trial["name"]) < (best[group]["score"], best[group]["trial"]):
            best[group] = {
                "params": {k: result.config[k] for k in grid_keys},
                **({"alpha": result.config["alpha"]} if "alpha" in result.config else {}),
                "hp": {k[3:]: result.config[k] for k in search["space"] if k.startswith("hp.")},
                "score": value,
                "metric": metric,
                "trial": trial["name"],
            }
    rows.sort(key=lambda r: r["trial"])
    text = write_summary(rows, sweep_out, spec)
    document = {
        "search": spec["name"],
        "metric": metric,
        "mode": "min",
        "space": search["space"],
        "evaluate": spec.get("evaluate", {}),
        "best": list(best.values()),
    }
    (sweep_out / "best_config.json").write_text(json.dumps(document, indent=1))
    echo(text)
    echo(f"best configs -> {sweep_out / 'best_config.json'} (feed them to a sweep with `tuned: <that path>`)")
    return document


def _first(dist: dict):
    """A representative value of a distribution, for checking the settings before any work."""
    ((kind, args),) = dist.items()
    return args[0] if kind in ("choice", "randint") else float(args[0])
