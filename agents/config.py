"""The hyperparameters each algorithm takes, with their types and ranges: the schema only.

Each algorithm has a frozen dataclass naming the SB3 constructor arguments (and policy keyword
arguments) a run may set; their values are the recipes' (``agents/hyperparams/<algo>.yml``, the
only place tuned values live), ``train.py --hp key=value`` overrides any of them, and a field a
run does not set takes SB3's default (``train.py --no-recipe``: the library's defaults).
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass

__all__ = [
    "ALGORITHMS",
    "OFF_POLICY",
    "PRIVILEGED_CRITIC",
    "POLICIES",
    "SBX_ALGORITHMS",
    "check_hyperparameters",
    "default_hyperparameters",
    "parse_overrides",
]


@dataclass(frozen=True)
class PPOConfig:
    learning_rate: float
    n_steps: int  # per env
    batch_size: int
    n_epochs: int
    gamma: float
    gae_lambda: float
    clip_range: float
    ent_coef: float
    log_std_init: float  # a policy keyword
    # generalised state-dependent exploration: noise that is a smooth function of the state
    # (resampled every sde_sample_freq steps, -1: once per rollout), not white noise, which the
    # rate cost |a - a_prev|^2 would charge at every step
    use_sde: bool
    sde_sample_freq: int
    # tanh-squash the action (a policy keyword; SB3 allows it with gSDE): an unsquashed mean can
    # drift past the action bounds, where clipping hides it from the gradient
    squash_output: bool
    net_arch: tuple[int, ...]  # a policy keyword


@dataclass(frozen=True)
class PPOLSTMConfig(PPOConfig):
    """sb3-contrib's RecurrentPPO (``MlpLstmPolicy``): PPO with an LSTM before the actor's (and
    the critic's) MLP, for the task's partial observation (boundary sensing only)."""

    lstm_hidden_size: int
    n_lstm_layers: int
    shared_lstm: bool  # False: each of actor and critic has its own LSTM (enable_critic_lstm)


@dataclass(frozen=True)
class SACConfig:
    learning_rate: float
    buffer_size: int
    learning_starts: int
    batch_size: int
    tau: float
    gamma: float
    train_freq: int
    gradient_steps: int  # per vector step
    ent_coef: str  # "auto", "auto_<initial value>" or a number
    target_entropy: float
    log_std_init: float
    use_sde: bool  # see PPOConfig
    sde_sample_freq: int
    net_arch: tuple[int, ...]


@dataclass(frozen=True)
class TD3Config:
    learning_rate: float
    buffer_size: int
    learning_starts: int
    batch_size: int
    tau: float
    gamma: float
    train_freq: int
    gradient_steps: int
    action_noise_std: float  # Gaussian exploration noise, in action units (none if not set)
    # target policy smoothing: the critic's target is evaluated at the target actor's action
    # plus clipped noise of this std, in action units
    target_policy_noise: float
    target_noise_clip: float
    policy_delay: int  # critic updates per actor update
    net_arch: tuple[int, ...]


@dataclass(frozen=True)
class SBXSACConfig:
    """SBX's SAC (JAX; the ``[jax]`` extra). Its actor always squashes with tanh and learns its
    log std as an output of the network, so it has no ``log_std_init``; ``use_sde`` holds the
    exploration noise for ``sde_sample_freq`` steps (SBX's stand-in for gSDE), not a
    state-dependent noise matrix."""

    learning_rate: float
    qf_learning_rate: float  # the critic's step size (``learning_rate`` if not set)
    buffer_size: int
    learning_starts: int
    batch_size: int
    tau: float
    gamma: float
    train_freq: int
    gradient_steps: int  # per vector step
    policy_delay: int  # critic updates per actor update
    ent_coef: str  # see SACConfig
    target_entropy: float
    use_sde: bool
    sde_sample_freq: int
    net_arch: tuple[int, ...]  # a policy keyword, the actor's and each critic's


@dataclass(frozen=True)
class SBXTQCConfig(SBXSACConfig):
    """SBX's TQC: SAC with a distributional critic, its target the quantiles of all critics
    less each critic's top ones (overestimation control)."""

    n_quantiles: int  # a policy keyword, per critic
    top_quantiles_to_drop_per_net: int


@dataclass(frozen=True)
class SBXCrossQConfig:
    """SBX's CrossQ: SAC without target networks, batch renormalisation in actor and critic,
    the current and next batch through the critic at once (Bhatt et al. 2024). SBX's default
    critics are [1024, 1024]; this task's sizes are chosen in ``agents/hyperparams/sbx_crossq.yml``."""

    learning_rate: float
    qf_learning_rate: float
    buffer_size: int
    learning_starts: int
    batch_size: int
    gamma: float
    train_freq: int
    gradient_steps: int
    policy_delay: int
    ent_coef: str
    target_entropy: float
    use_sde: bool
    sde_sample_freq: int
    net_arch: tuple[int, ...]  # a policy keyword: the actor's
    critic_net_arch: tuple[int, ...]  # a policy keyword: each critic's


ALGORITHMS = {
    "ppo": PPOConfig,
    "ppo_lstm": PPOLSTMConfig,
    "sac": SACConfig,
    "td3": TD3Config,
    "sbx_sac": SBXSACConfig,
    "sbx_tqc": SBXTQCConfig,
    "sbx_crossq": SBXCrossQConfig,
}
#: The algorithms with a replay buffer (the others learn from rollouts of the current policy).
OFF_POLICY = ("sac", "td3", "sbx_sac", "sbx_tqc", "sbx_crossq")
#: The algorithms that take a privileged critic (:mod:`agents.privileged`): an on-policy and an off-policy one.
PRIVILEGED_CRITIC = ("ppo", "sac")
#: The algorithms of SBX (JAX, the ``[jax]`` extra): their parameters and random keys are JAX's.
SBX_ALGORITHMS = ("sbx_sac", "sbx_tqc", "sbx_crossq")
#: The SB3 policy of each algorithm (rl-zoo3's ``policy`` key of a recipe entry).
POLICIES = {
    "ppo": "MlpPolicy",
    "ppo_lstm": "MlpLstmPolicy",
    "sac": "MlpPolicy",
    "td3": "MlpPolicy",
    **dict.fromkeys(SBX_ALGORITHMS, "MlpPolicy"),
}


def default_hyperparameters(algo: str, env_id: str, residual: bool = False) -> dict:
    """The hyperparameters of the recipe of ``algo`` for ``env_id`` (:func:`agents.recipes.load_recipe`)."""
    from agents.recipes import load_recipe

    if algo not in ALGORITHMS:
        raise ValueError(f"algo must be one of {sorted(ALGORITHMS)}, got {algo!r}")
    return dict(load_recipe(algo, env_id, residual)["hyperparameters"])


def parse_overrides(algo: str, items: list[str]) -> dict:
    """``["key=value", ...]`` to typed values, checked against ``algo``'s fields."""
    fields = {f.name: f for f in dataclasses.fields(ALGORITHMS[algo])}
    out = {}
    for item in items:
        key, sep, raw = item.partition("=")
        if not sep or key not in fields:
            raise ValueError(f"--hp expects key=value with key one of {sorted(fields)} for {algo}, got {item!r}")
        kind = str(fields[key].type)  # the annotation's text (``from __future__ import annotations``)
        try:
            if kind.startswith("tuple"):
                value = [int(v) for v in json.loads(raw)] if raw.startswith("[") else [int(v) for v in raw.split(",")]
            elif kind == "bool":
                if raw.lower() not in _BOOLEANS:
                    raise ValueError
                value = _BOOLEANS[raw.lower()]
            elif kind == "int":
                value = int(raw)
            elif kind == "float":
                value = float(raw)
            else:
                value = raw
        except ValueError:
            raise ValueError(
                f"--hp {key} expects a {'tuple' if kind.startswith('tuple') else kind}, got {raw!r}"
            ) from None
        out[key] = value
    check_hyperparameters(algo, out)
    return out


_BOOLEANS = {"true": True, "1": True, "yes": True, "false": False, "0": False, "no": False}


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _whole(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _sac_ent_coef(v) -> bool:
    if isinstance(v, str):
        head, _, tail = v.partition("_")
        if head == "auto":
            try:
                return not tail or float(tail) > 0
            except ValueError:
                return False
        try:
            v = float(v)
        except ValueError:
            return False
    return _finite(v) and v >= 0


#: The allowed range of every hyperparameter: ``{field: (check, what is allowed)}``.
_RANGES = {
    "learning_rate": (lambda v: _finite(v) and v > 0, "a finite number > 0"),
    "n_steps": (lambda v: _whole(v) and v >= 2, "an integer >= 2"),
    "batch_size": (lambda v: _whole(v) and v >= 1, "an integer >= 1"),
    "n_epochs": (lambda v: _whole(v) and v >= 1, "an integer >= 1"),
    "gamma": (lambda v: _finite(v) and 0 < v <= 1, "in (0, 1]"),
    "gae_lambda": (lambda v: _finite(v) and 0 <= v <= 1, "in [0, 1]"),
    "clip_range": (lambda v: _finite(v) and v > 0, "a finite number > 0"),
    "ent_coef": (lambda v: _finite(v) and v >= 0, "a finite number >= 0"),
    "log_std_init": (lambda v: _finite(v) and -20 <= v <= 2, "in [-20, 2]"),
    "sde_sample_freq": (lambda v: _whole(v) and (v == -1 or v >= 1), "-1 (once per rollout) or an integer >= 1"),
    "net_arch": (lambda v: len(v) >= 1 and all(_whole(n) and n >= 1 for n in v), "one or more layer sizes >= 1"),
    "buffer_size": (lambda v: _whole(v) and v >= 1, "an integer >= 1"),
    "learning_starts": (lambda v: _whole(v) and v >= 0, "an integer >= 0"),
    "tau": (lambda v: _finite(v) and 0 < v <= 1, "in (0, 1]"),
    "train_freq": (lambda v: _whole(v) and v >= 1, "an integer >= 1"),
    "gradient_steps": (lambda v: _whole(v) and (v == -1 or v >= 1), "-1 (as many as env steps) or an integer >= 1"),
    "target_entropy": (_finite, "a finite number"),
    "action_noise_std": (lambda v: _finite(v) and v >= 0, "a finite number >= 0"),
    "target_policy_noise": (lambda v: _finite(v) and v >= 0, "a finite number >= 0"),
    "target_noise_clip": (lambda v: _finite(v) and v >= 0, "a finite number >= 0"),
    "policy_delay": (lambda v: _whole(v) and v >= 1, "an integer >= 1"),
    "lstm_hidden_size": (lambda v: _whole(v) and v >= 1, "an integer >= 1"),
    "n_lstm_layers": (lambda v: _whole(v) and v >= 1, "an integer >= 1"),
    "qf_learning_rate": (lambda v: _finite(v) and v > 0, "a finite number > 0"),
    "n_quantiles": (lambda v: _whole(v) and v >= 1, "an integer >= 1"),
    "top_quantiles_to_drop_per_net": (lambda v: _whole(v) and v >= 0, "an integer >= 0"),
    "critic_net_arch": (
        lambda v: len(v) >= 1 and all(_whole(n) and n >= 1 for n in v),
        "one or more layer sizes >= 1",
    ),
}
_SAC_ENT_COEF = {"ent_coef": (_sac_ent_coef, "'auto', 'auto_<initial value > 0>' or a number >= 0")}
_RANGES_BY_ALGO = {"sac": _SAC_ENT_COEF, **dict.fromkeys(SBX_ALGORITHMS, _SAC_ENT_COEF)}


def check_hyperparameters(algo: str, values: dict) -> None:
    """A clear error naming the first hyperparameter of ``values`` outside its range."""
    for key, value in values.items():
        check, allowed = _RANGES_BY_ALGO.get(algo, {}).get(key) or _RANGES.get(key, (lambda v: True, ""))
        if not check(value):
            raise ValueError(f"--hp {key} must be {allowed} for {algo}, got {value!r}")
