"""Default hyperparameters of every algorithm, in one readable place.

Each algorithm has a frozen dataclass of the SB3 constructor arguments we set; anything
not listed is SB3's default. ``train.py --hp key=value`` overrides any field. The values
were chosen for this 2-core machine: small MLPs, short rollouts, a modest replay buffer.
Per-task changes live in ``TASK_OVERRIDES``.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass

__all__ = [
    "ALGORITHMS",
    "OFF_POLICY",
    "POLICIES",
    "RESIDUAL_ALPHA",
    "TASK_OVERRIDES",
    "check_hyperparameters",
    "default_hyperparameters",
    "parse_overrides",
]


@dataclass(frozen=True)
class PPOConfig:
    learning_rate: float = 1e-4  # 3e-4 drifted away from the best residual policy (results/README.md)
    n_steps: int = 256  # per env: 8 envs x 256 = 2048 transitions per update
    batch_size: int = 256
    n_epochs: int = 10
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_range: float = 0.2
    ent_coef: float = 0.0
    log_std_init: float = -2.0  # a quiet start: residual corrections begin small
    # generalised state-dependent exploration: noise that is a smooth function of the state
    # (resampled every sde_sample_freq steps, -1: once per rollout), not white noise, which the
    # rate cost |a - a_prev|^2 would charge at every step
    use_sde: bool = True
    sde_sample_freq: int = -1
    # tanh-squash the action (SB3 allows it with gSDE): an unsquashed mean drifts past the
    # action bounds, where clipping hides it from the gradient (measured: PPO from scratch on
    # the nominal task saturates 55-81 % of its steps after 1M steps, then crashes)
    squash_output: bool = False
    net_arch: tuple[int, ...] = (64, 64)


@dataclass(frozen=True)
class PPOLSTMConfig(PPOConfig):
    """sb3-contrib's RecurrentPPO (``MlpLstmPolicy``): PPO with an LSTM before the actor's (and
    the critic's) MLP, for the task's partial observation (boundary sensing only)."""

    lstm_hidden_size: int = 64
    n_lstm_layers: int = 1
    shared_lstm: bool = False  # each of actor and critic has its own LSTM (enable_critic_lstm)


@dataclass(frozen=True)
class SACConfig:
    learning_rate: float = 3e-4
    buffer_size: int = 200_000
    learning_starts: int = 2_000
    batch_size: int = 256
    tau: float = 0.005
    gamma: float = 0.99
    train_freq: int = 1
    gradient_steps: int = 2  # per vector step (8 transitions)
    ent_coef: str = "auto"
    target_entropy: float = -3.0  # SB3's "auto" for 3-D actions; lower means quieter exploration
    log_std_init: float = -3.0
    use_sde: bool = False  # see PPOConfig
    sde_sample_freq: int = -1
    net_arch: tuple[int, ...] = (64, 64)


@dataclass(frozen=True)
class TD3Config:
    learning_rate: float = 1e-3
    buffer_size: int = 200_000
    learning_starts: int = 2_000
    batch_size: int = 256
    tau: float = 0.005
    gamma: float = 0.99
    train_freq: int = 1
    gradient_steps: int = 2
    action_noise_std: float = 0.1  # Gaussian exploration noise, in action units
    # target policy smoothing (SB3's defaults): the critic's target is evaluated at the target
    # actor's action plus clipped noise of this std, in action units
    target_policy_noise: float = 0.2
    target_noise_clip: float = 0.5
    policy_delay: int = 2  # critic updates per actor update
    net_arch: tuple[int, ...] = (64, 64)


ALGORITHMS = {"ppo": PPOConfig, "ppo_lstm": PPOLSTMConfig, "sac": SACConfig, "td3": TD3Config}
#: The algorithms with a replay buffer (the others learn from rollouts of the current policy).
OFF_POLICY = ("sac", "td3")
#: The SB3 policy of each algorithm (rl-zoo3's ``policy`` key of a recipe entry).
POLICIES = {"ppo": "MlpPolicy", "ppo_lstm": "MlpLstmPolicy", "sac": "MlpPolicy", "td3": "MlpPolicy"}

#: Default residual size ``alpha`` (a fraction of the force limits) per algorithm, chosen by the
#: short searches reported in results/README.md: PPO with gSDE improves steadily at 0.5; SAC and
#: TD3 made the law worse at 0.2 from their first evaluations (TD3's deterministic actor runs to
#: the residual's bounds: results/diagnostics/residual_offpolicy/), so they take 0.1.
RESIDUAL_ALPHA = {"ppo": 0.5, "ppo_lstm": 0.5, "sac": 0.1, "td3": 0.1}

#: Per-task changes to the defaults: {env_id: {algo: {field: value}}}.
TASK_OVERRIDES: dict[str, dict[str, dict]] = {
    "RiserVessel3DRandom-v1": {"ppo": {"ent_coef": 0.001}},
}


def default_hyperparameters(algo: str, env_id: str) -> dict:
    """The defaults of ``algo`` on ``env_id`` as a plain (JSON-safe) dict."""
    if algo not in ALGORITHMS:
        raise ValueError(f"algo must be one of {sorted(ALGORITHMS)}, got {algo!r}")
    values = dataclasses.asdict(ALGORITHMS[algo]())
    values.update(TASK_OVERRIDES.get(env_id, {}).get(algo, {}))
    values["net_arch"] = list(values["net_arch"])
    return values


def parse_overrides(algo: str, items: list[str]) -> dict:
    """``["key=value", ...]`` to typed values, checked against ``algo``'s fields."""
    fields = {f.name: f for f in dataclasses.fields(ALGORITHMS[algo])}
    out = {}
    for item in items:
        key, sep, raw = item.partition("=")
        if not sep or key not in fields:
            raise ValueError(f"--hp expects key=value with key one of {sorted(fields)} for {algo}, got {item!r}")
        default = getattr(ALGORITHMS[algo](), key)
        try:
            if isinstance(default, tuple):
                value = [int(v) for v in json.loads(raw)] if raw.startswith("[") else [int(v) for v in raw.split(",")]
            elif isinstance(default, bool):
                if raw.lower() not in _BOOLEANS:
                    raise ValueError
                value = _BOOLEANS[raw.lower()]
            elif isinstance(default, int):
                value = int(raw)
            elif isinstance(default, float):
                value = float(raw)
            else:
                value = raw
        except ValueError:
            raise ValueError(f"--hp {key} expects a {type(default).__name__}, got {raw!r}") from None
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
}
_RANGES_BY_ALGO = {"sac": {"ent_coef": (_sac_ent_coef, "'auto', 'auto_<initial value > 0>' or a number >= 0")}}


def check_hyperparameters(algo: str, values: dict) -> None:
    """A clear error naming the first hyperparameter of ``values`` outside its range."""
    for key, value in values.items():
        check, allowed = _RANGES_BY_ALGO.get(algo, {}).get(key) or _RANGES.get(key, (lambda v: True, ""))
        if not check(value):
            raise ValueError(f"--hp {key} must be {allowed} for {algo}, got {value!r}")
