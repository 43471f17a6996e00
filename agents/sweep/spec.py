"""The sweep file: its keys, loading and structural checks."""

from __future__ import annotations

import json
import re
from pathlib import Path

TRAIN_KEYS = {
    "algo",
    "env",
    "residual",
    "alpha",
    "history",
    "smoothing",
    "base",
    "normalize",
    "normalize_reward",
    "action_repeat",
    "action_ramp",
    "action_scale",
    "zero_init",
    "critic_warmup",
    "evaluate_start",
    "recipe",
    "previous_action",
    "rate_penalty",
    "timesteps",
    "seed",
    "n_envs",
    "eval_freq",
    "eval_episodes",
    "eval_seed",
    "checkpoint_freq",
    "env_kwargs",
}
EVALUATE_KEYS = {"policies", "episodes", "seed", "split", "env_kwargs", "no_plots"}
RAY_KEYS = {"cpus_per_trial", "max_retries"}
SPEC_KEYS = {"name", "out", "grid", "train", "evaluate", "ray", "search", "tuned"}
SEARCH_KEYS = {"space", "num_samples", "seed", "metric"}
DISTRIBUTIONS = {"uniform", "loguniform", "choice", "randint"}
SEARCH_METRICS = {"score", "relative_score"}


class SpecError(ValueError):
    """A sweep file that cannot be run as written."""


def load_spec(path: str | Path) -> dict:
    """Read a sweep file (YAML or JSON) and check its structure."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise SpecError(f"no sweep file {path}")
    try:
        spec = yaml.safe_load(path.read_bytes().decode("utf-8"))
    except UnicodeDecodeError:
        raise SpecError(f"{path}: not a sweep file (not UTF-8 text)") from None
    except yaml.YAMLError as error:
        where = getattr(error, "problem_mark", None)
        at = f" at line {where.line + 1}, column {where.column + 1}" if where is not None else ""
        problem = getattr(error, "problem", None) or type(error).__name__
        raise SpecError(f"{path}: not valid YAML{at} ({problem})") from None
    if not isinstance(spec, dict):
        raise SpecError(f"{path}: a sweep file is a mapping, got {type(spec).__name__}")
    spec.setdefault("name", path.stem)
    check_spec(spec)
    return spec


def check_name(where: str, name) -> str:
    """A sweep's or a trial's name: one directory's name, which stays inside its folder (letters,
    digits, '_', '-', '.', '+', and not only dots: no '..', no separator, not absolute)."""
    if not isinstance(name, str) or not re.fullmatch(r"[\w.+-]+", name) or set(name) == {"."}:
        raise SpecError(
            f"{where} must be a directory name of letters, digits, '_', '-', '+', '.' (not only dots), got {name!r}"
        )
    return name


def _check_keys(where: str, mapping, allowed: set[str], hp_allowed: bool = False) -> None:
    if not isinstance(mapping, dict):
        raise SpecError(f"{where} must be a mapping, got {mapping!r}")
    for key in mapping:
        if key in allowed or (hp_allowed and isinstance(key, str) and key.startswith("hp.")):
            continue
        extra = " or hp.<field>" if hp_allowed else ""
        raise SpecError(f"{where}: unknown key {key!r} (one of {sorted(allowed)}{extra})")


def check_spec(spec: dict) -> None:
    """Structural checks; the values themselves are checked by ``train.py``'s parser in
    :func:`expand_trials`, before any work starts."""
    _check_keys("sweep file", spec, SPEC_KEYS)
    check_name("name", spec["name"])
    grid = spec.get("grid", {})
    _check_keys("grid", grid, TRAIN_KEYS - {"env_kwargs"}, hp_allowed=True)
    for key, values in grid.items():
        if not isinstance(values, list) or not values:
            raise SpecError(f"grid.{key} must be a non-empty list, got {values!r}")
        if len(set(map(json.dumps, values))) != len(values):
            raise SpecError(f"grid.{key} repeats a value: {values!r}")
    train = spec.get("train", {})
    _check_keys("train", train, TRAIN_KEYS | {"hp"}, hp_allowed=True)
    if not isinstance(train.get("hp", {}), dict) or not all(isinstance(v, dict) for v in train.get("hp", {}).values()):
        raise SpecError("train.hp maps an algorithm to its hyperparameters, e.g. {sac: {batch_size: 64}}")
    overlap = set(grid) & set(train)
    if overlap:
        raise SpecError(f"{sorted(overlap)} both in grid and train")
    _check_keys("evaluate", spec.get("evaluate", {}), EVALUATE_KEYS)
    _check_keys("ray", spec.get("ray", {}), RAY_KEYS)
    ray_opts = spec.get("ray", {})
    if not (isinstance(ray_opts.get("cpus_per_trial", 1), int) and ray_opts.get("cpus_per_trial", 1) >= 1):
        raise SpecError("ray.cpus_per_trial must be an integer >= 1")
    if not (isinstance(ray_opts.get("max_retries", 3), int) and ray_opts.get("max_retries", 3) >= 0):
        raise SpecError("ray.max_retries must be an integer >= 0")
    if "search" in spec:
        search = spec["search"]
        _check_keys("search", search, SEARCH_KEYS)
        space = search.get("space")
        if not isinstance(space, dict) or not space:
            raise SpecError("search.space must map parameters to distributions, e.g. alpha: {uniform: [0.05, 0.5]}")
        _check_keys("search.space", space, {"alpha"}, hp_allowed=True)
        for key, dist in space.items():
            if not (isinstance(dist, dict) and len(dist) == 1 and next(iter(dist)) in DISTRIBUTIONS):
                raise SpecError(f"search.space.{key}: one of {sorted(DISTRIBUTIONS)} with its arguments, got {dist!r}")
        if set(space) & (set(grid) | set(train)):
            raise SpecError(f"search.space keys {sorted(set(space) & (set(grid) | set(train)))} also fixed elsewhere")
        if search.get("metric", "score") not in SEARCH_METRICS:
            raise SpecError(f"search.metric must be one of {sorted(SEARCH_METRICS)}")
        if "tuned" in spec:
            raise SpecError("a search file cannot also take tuned configs")
