"""Training recipes kept as data: ``agents/hyperparams/<algo>.yml``, in rl-baselines3-zoo's format.

One entry per registered id (from scratch: the task's id; residual: the task's residual id,
``riser_gym.RESIDUAL_ENV_IDS``), with a ``default`` entry where one is given. rl-zoo3 reads the
files as they are (``--conf-file``); ``train.py`` reads the same entries through
:func:`load_recipe` (unless ``--no-recipe``), which turns them into a run's settings
(:meth:`agents.run.RunConfig.from_settings`):

===================================================  ==========================================
entry                                                train.py
===================================================  ==========================================
``n_envs``, ``n_timesteps``                          ``--n-envs``, ``--timesteps``
``normalize: "{'norm_obs': a, 'norm_reward': b}"``   ``--normalize``, ``--normalize-reward``
``env_wrapper: riser_gym.wrappers.ActionRepeat``     ``--action-repeat`` (its ``repeat``), ``--action-ramp`` (``ramp``)
``env_wrapper: riser_gym.wrappers.PreviousAction``   ``--previous-action``
``frame_stack``                                      ``--history``
``env_kwargs: {alpha, base, smoothing}`` (residual)  ``--alpha``, ``--base``, ``--smoothing``
``env_kwargs`` of the task (``TaskConfig``'s)       ``--env-kwargs`` (given ones win, key by key)
``policy_kwargs: "dict(...)"``                       ``--hp log_std_init=... squash_output=... net_arch=...``
``net_arch={'pi': [...], 'qf': [...]}`` (CrossQ)     ``--hp net_arch=... critic_net_arch=...``
``noise_type: normal``, ``noise_std`` (TD3)          ``--hp action_noise_std=...``
anything else                                        ``--hp key=value``
===================================================  ==========================================

PyYAML is imported only here, when a recipe is read.
"""

from __future__ import annotations

import ast
from pathlib import Path

__all__ = ["RECIPE_DIR", "Recipe", "load_recipe", "recipe_key", "recipe_path"]

RECIPE_DIR = Path(__file__).with_name("hyperparams")
#: The entry keys that are not model keyword arguments (rl-zoo3 takes them out too).
_SETTINGS = ("n_envs", "n_timesteps", "policy", "normalize", "env_wrapper", "frame_stack", "env_kwargs")
_POLICY_KWARGS = (
    "log_std_init",
    "squash_output",
    "net_arch",
    "lstm_hidden_size",
    "n_lstm_layers",
    "shared_lstm",
    "n_quantiles",
)
_RESIDUAL_KWARGS = ("alpha", "base", "smoothing")


class Recipe(dict):
    """train.py settings (``{dest: value}``, ``hyperparameters`` among them) read from one
    entry; ``source`` names the file and the entry (``agents/hyperparams/ppo.yml#RiserVessel3D-v1``,
    recorded as a run's ``recipe``)."""

    source: str = ""


def recipe_path(algo: str) -> Path:
    return RECIPE_DIR / f"{algo}.yml"


def recipe_key(env_id: str, residual: bool) -> str:
    """The id whose entry a run uses: the task's own id, or its residual id. A task of the suite
    (:mod:`riser_gym.scenarios`) uses its base task's entries, the random task's, until it has
    entries of its own."""
    from riser_gym import ENV_IDS, RESIDUAL_ENV_IDS
    from riser_gym.registration import SUITE_BASE_ID, suite_env_ids

    if env_id in suite_env_ids():
        env_id = SUITE_BASE_ID
    if not residual:
        return env_id
    for residual_id, kwargs in RESIDUAL_ENV_IDS.items():  # a residual id has its task's kwargs
        if env_id in ENV_IDS and kwargs == ENV_IDS[env_id]:
            return residual_id
    raise ValueError(f"no residual id for env {env_id!r}: a recipe exists for {sorted(RESIDUAL_ENV_IDS)}")


def _display(path: Path) -> str:
    """``path`` relative to the checkout (``agents/hyperparams/ppo.yml``), or its name if it is outside."""
    try:
        return path.resolve().relative_to(RECIPE_DIR.parents[1]).as_posix()
    except ValueError:
        return path.name


def _literal(text, what: str):
    """A Python literal, or ``dict(key=literal, ...)`` as rl-zoo3 writes policy kwargs."""
    if not isinstance(text, str):
        return text
    node = ast.parse(text, mode="eval").body
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict" and not node.args:
        return {kw.arg: ast.literal_eval(kw.value) for kw in node.keywords}
    try:
        return ast.literal_eval(node)
    except ValueError as error:
        raise ValueError(f"{what}: {text!r} is not a literal or dict(...) of literals") from error


#: The agent-side wrappers train.py knows, as rl-zoo3 names them, in the order they must be listed
#: (rl-zoo3 applies the list in order, the first innermost, as train.py stacks them).
_WRAPPERS = {
    "riser_gym.wrappers.ActionRepeat": "action_repeat",
    "riser_gym.wrappers.ActionScale": "action_scale",
    "riser_gym.wrappers.PreviousAction": "previous_action",
}
_WRAPPER_KWARGS = {"action_repeat": ("repeat", "ramp"), "action_scale": ("scale",), "previous_action": ()}


def _wrappers(wrappers, source: str) -> dict:
    """``{action_repeat, action_ramp, action_scale, previous_action}`` of an ``env_wrapper`` entry,
    each wrapper at most once and in :data:`_WRAPPERS`' order (PreviousAction outermost: the
    agent observes its own action, before ActionScale scales it)."""
    from riser_gym.wrappers import check_action_scale

    settings = {"action_repeat": 1, "action_ramp": False, "action_scale": 1.0, "previous_action": False}
    order = list(_WRAPPERS.values())
    seen: list[str] = []
    wrappers = [] if wrappers is None else wrappers if isinstance(wrappers, list) else [wrappers]
    for wrapper in wrappers:
        name, kwargs = next(iter(wrapper.items())) if isinstance(wrapper, dict) else (wrapper, {})
        if name not in _WRAPPERS:
            raise ValueError(f"{source}: env_wrapper {name!r} is not one train.py knows {sorted(_WRAPPERS)}")
        setting, kwargs, short = _WRAPPERS[name], kwargs or {}, name.rsplit(".", 1)[1]
        if setting in seen:
            raise ValueError(f"{source}: env_wrapper lists {short} twice")
        later = [s for s in seen if order.index(s) > order.index(setting)]
        if later:
            before = [n.rsplit(".", 1)[1] for n, s in _WRAPPERS.items() if s in later]
            raise ValueError(f"{source}: env_wrapper lists {', '.join(before)} before {short}")
        seen.append(setting)
        unknown = set(kwargs) - set(_WRAPPER_KWARGS[setting])
        if unknown:
            allowed = " and ".join(_WRAPPER_KWARGS[setting]) or "no arguments"
            raise ValueError(f"{source}: {short} takes {allowed}, not {sorted(unknown)}")
        if setting == "action_repeat":
            settings["action_repeat"] = int(kwargs.get("repeat", 10))
            settings["action_ramp"] = bool(kwargs.get("ramp", False))
        elif setting == "action_scale":
            try:
                settings["action_scale"] = check_action_scale(kwargs.get("scale", 1.0))
            except ValueError as error:
                raise ValueError(f"{source}: ActionScale: {error}") from error
        else:
            settings["previous_action"] = True
    return settings


def load_recipe(algo: str, env_id: str, residual: bool, path: str | Path | None = None) -> Recipe:
    """The recipe of ``algo`` for ``env_id`` (from scratch or ``residual``) as train.py settings."""
    import yaml

    path = Path(path) if path is not None else recipe_path(algo)
    if not path.is_file():
        raise ValueError(f"no recipe file {path} for algo {algo!r}")
    entries = yaml.safe_load(path.read_text()) or {}
    key = recipe_key(env_id, residual)
    name = key if key in entries else "default" if "default" in entries else None
    if name is None:
        raise ValueError(f"{path} has no entry for {key} (and no default entry)")
    entry = dict(entries[name])
    source = f"{_display(path)}#{name}"
    from agents.config import POLICIES

    policy = POLICIES[algo]
    if entry.get("policy", policy) != policy:
        raise ValueError(f"{source}: policy must be {policy}, got {entry['policy']!r}")
    recipe = Recipe()
    recipe.source = source
    if "n_envs" in entry:
        recipe["n_envs"] = int(entry["n_envs"])
    if "n_timesteps" in entry:
        recipe["timesteps"] = int(float(entry["n_timesteps"]))
    normalize = _literal(entry.get("normalize", False), f"{source}: normalize")
    if isinstance(normalize, dict):
        recipe["normalize"] = bool(normalize.get("norm_obs", True))
        recipe["normalize_reward"] = bool(normalize.get("norm_reward", True))
    else:
        recipe["normalize"] = recipe["normalize_reward"] = bool(normalize)
    recipe.update(_wrappers(entry.get("env_wrapper"), source))
    recipe["history"] = int(entry.get("frame_stack", 1))
    from riser_gym.envs.task import TaskConfig

    for key, value in (entry.get("env_kwargs") or {}).items():
        if residual and key in _RESIDUAL_KWARGS:
            recipe[key] = value
        elif key in TaskConfig.__dataclass_fields__:
            recipe.setdefault("task_kwargs", {})[key] = value
        else:
            what = "a residual setting or a task keyword" if residual else "a task keyword (TaskConfig)"
            raise ValueError(f"{source}: env_kwargs {key!r} is not {what} train.py knows")
    hyperparameters = {key: value for key, value in entry.items() if key not in _SETTINGS}
    policy_kwargs = _literal(hyperparameters.pop("policy_kwargs", {}), f"{source}: policy_kwargs")
    for key, value in policy_kwargs.items():
        if key not in _POLICY_KWARGS:
            raise ValueError(f"{source}: policy_kwargs {key!r} is not one train.py knows {_POLICY_KWARGS}")
        hyperparameters[key] = value
    if isinstance(hyperparameters.get("net_arch"), dict):  # {'pi': [...], 'qf': [...]}: the actor's and the critics'
        arch = hyperparameters.pop("net_arch")
        if set(arch) != {"pi", "qf"}:
            raise ValueError(f"{source}: a net_arch dict has the keys pi and qf, got {sorted(arch)}")
        hyperparameters.update(net_arch=arch["pi"], critic_net_arch=arch["qf"])
    if "noise_type" in hyperparameters:
        if hyperparameters.pop("noise_type") != "normal":
            raise ValueError(f"{source}: noise_type must be 'normal'")
        hyperparameters["action_noise_std"] = hyperparameters.pop("noise_std")
    recipe["hyperparameters"] = _typed(algo, hyperparameters, source)
    return recipe


def _typed(algo: str, hyperparameters: dict, source: str) -> dict:
    """The entry's hyperparameters typed and range-checked as ``--hp`` values are (YAML reads
    ``3e-4`` as a string, for one)."""
    import json

    from agents.config import parse_overrides

    def text(value) -> str:
        if isinstance(value, bool):
            return str(value).lower()
        return json.dumps(list(value)) if isinstance(value, (list, tuple)) else str(value)

    try:
        return parse_overrides(algo, [f"{key}={text(value)}" for key, value in hyperparameters.items()])
    except ValueError as error:
        raise ValueError(f"{source}: {error}") from None
