"""A training run's settings, typed: :class:`RunConfig`, what a run's ``config.json`` holds.

Each default is written once, here (a field's default); :meth:`RunConfig.from_settings` is the
one mapping from a command's settings (``train.py``'s flags, a sweep trial's ``train:`` block)
to a run: the settings given win, the rest come from the recipe of the algorithm for the task
(:mod:`agents.recipes`; the only place tuned values live) or, with ``recipe: false``, from the
defaults here and SB3's. :meth:`RunConfig.check` checks every setting, raising a ``ValueError``
that names the parameter (as its ``train.py`` flag) and its range. :meth:`RunConfig.load` reads a
run's ``config.json``, migrating the files older runs wrote (fields added since take the value
those runs had).

Importing this module imports neither SB3 nor torch.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from riser_gym.protocol import VALIDATION_SEED, check_training_split

__all__ = ["DEFAULT_EVAL_SEED", "RESIDUAL_CRITIC_WARMUP_ROLLOUTS", "RESIDUAL_LOG_STD_INIT", "RunConfig", "flag"]

#: The periodic evaluation (model selection) runs on validation seeds ``eval_seed + i``
#: (:mod:`riser_gym.protocol`): training seeds never reach them, and test seeds are never used.
DEFAULT_EVAL_SEED = VALIDATION_SEED

#: A residual on-policy run's start (Silver et al. 2018, Johannink et al. 2019: the residual starts
#: at zero, with little noise, after its critic): the initial log-std of the policy's noise (gSDE's
#: -6 costs the base laws of the hard tasks 4-5 % on the validation episodes, the recipes' -3
#: 12-15 times their cost; docs/training.md, "Residual RL") and the rollouts of critic warm-up.
#: On the suite's tasks only: their residual runs take the random task's recipe, whose noise was
#: searched for the adaptive law (a weak base, far from its task's optimum) and not for their
#: near-optimal designs; the base tasks' residual recipes keep the noise they were searched with,
#: and which their committed models were trained with.
RESIDUAL_LOG_STD_INIT = -6.0
RESIDUAL_CRITIC_WARMUP_ROLLOUTS = 4
#: The algorithms that learn from rollouts of their current policy (critic warm-up is theirs).
ON_POLICY = ("ppo", "ppo_lstm")


def flag(name: str) -> str:
    """The ``train.py`` flag of a :class:`RunConfig` field."""
    return "--" + name.replace("_", "-")


@dataclass(frozen=True)
class RunConfig:
    """Every setting of a training run (``config.json``).

    Args:
        algo: the algorithm (:data:`agents.config.ALGORITHMS`).
        env: the registered task id.
        residual: learn a correction on top of the base law ``base`` (residual RL).
        alpha: the residual's size, a fraction of the force limits, in [0, 1].
        base: the baseline the residual corrects (:data:`baselines.residual.BASE_LAWS`).
        smoothing: low-pass factor in [0, 1) of the residual correction.
        history: observations stacked for the agent.
        previous_action: the agent observes its previous action too.
        privileged_critic: the critic sees the simulator's true state in training
            (:mod:`agents.privileged`); the actor, and so the saved policy, only the sensors.
        normalize: running normalisation of the agent's observations.
        normalize_reward: the reward scaled by a running estimate of the return's std (training only).
        rate_penalty: the rate cost is charged this many times in the training reward.
        action_repeat: control periods an agent step holds its action for (training).
        action_ramp: ramp each action in from the previous one over its periods.
        action_scale: the agent's unit action as a fraction, in (0, 1], of the force limits.
        zero_init: the untrained agent's action is zero (its action head zeroed).
        critic_warmup: env steps at the start in which only the critic learns, the actor frozen
            (on-policy algorithms; a residual run's critic then knows the base law's values
            before the first policy update moves it).
        evaluate_start: the untrained policy is evaluated at step 0 and is a candidate of model
            selection (a zero-initialised residual's is its base law: nothing that scores worse
            on the validation episodes is selected).
        timesteps: the budget in steps of the agent's env (exact); with ``action_repeat`` > 1
            each holds that many control periods of the task (:attr:`env_steps`).
        seed: the training seed, in [0, 10000).
        n_envs: envs in the training batch.
        out: the run directory.
        eval_freq, eval_episodes, eval_seed: the periodic evaluation's grid, size and first seed.
        checkpoint_freq: env steps between checkpoints.
        hyperparameters: the algorithm's arguments (:mod:`agents.config`); those not given are SB3's.
        env_kwargs: the task's keyword arguments.
        progress_bar: show a progress bar while training.
        recipe: the recipe entry the run took its settings from (``<file>#<entry>``), or ``None``.
        versions, command: the packages and the command of the run's start (recorded, not settings).
    """

    algo: str = "ppo"
    env: str = "RiserVessel3D-v1"
    residual: bool = True
    alpha: float = 0.5
    base: str = "adaptive"
    smoothing: float = 0.0
    history: int = 1
    previous_action: bool = False
    privileged_critic: bool = False
    normalize: bool = False
    normalize_reward: bool = False
    rate_penalty: float = 1.0
    action_repeat: int = 1
    action_ramp: bool = False
    action_scale: float = 1.0
    zero_init: bool = False
    critic_warmup: int = 0
    evaluate_start: bool = False
    timesteps: int = 30_000
    seed: int = 0
    n_envs: int = 8
    out: str = ""
    eval_freq: int = 5_000
    eval_episodes: int = 4
    eval_seed: int = DEFAULT_EVAL_SEED
    checkpoint_freq: int = 10_000
    hyperparameters: dict = field(default_factory=dict)
    env_kwargs: dict = field(default_factory=dict)
    progress_bar: bool = True
    recipe: str | None = None
    versions: dict | None = None
    command: str | None = None

    # ------------------------------------------------------------------ derived values
    @property
    def run_dir(self) -> Path:
        return Path(self.out or default_out(self.algo, self.env, self.residual, self.seed))

    @property
    def env_steps(self) -> int:
        """The budget in the task's control periods (0.1 s env steps): ``timesteps`` counts the
        agent's decisions, each held for ``action_repeat`` periods. Budgets are compared in these."""
        return self.timesteps * self.action_repeat

    @property
    def gamma(self) -> float:
        """The discount (SB3's default 0.99 where the hyperparameters do not set it): the reward
        normaliser's too."""
        return float(self.hyperparameters.get("gamma", 0.99))

    @property
    def agent_stack(self) -> dict:
        """The agent-side settings of :func:`agents.factory.make_vec_env` that the run fixes: the
        same stack in training, in the periodic evaluation and in ``evaluate.py``."""
        return {
            "residual": self.residual,
            "alpha": self.alpha,
            "history": self.history,
            "normalize": self.normalize,
            "smoothing": self.smoothing,
            "base": self.base,
            "previous_action": self.previous_action,
            "privileged_critic": self.privileged_critic,
            "action_scale": self.action_scale,
        }

    def replace(self, **changes) -> RunConfig:
        return dataclasses.replace(self, **changes)

    # ------------------------------------------------------------------ from a command's settings
    @classmethod
    def from_settings(cls, settings: Mapping, hp: Mapping | Sequence[str] = ()) -> RunConfig:
        """The run of a command's ``settings`` (``{field: value}``, the fields given) and
        hyperparameter overrides ``hp`` (``--hp``'s ``["key=value", ...]`` or a dict).

        ``settings["recipe"]``: absent, the recipe's settings and hyperparameters for those not
        given, with the quick budget (``timesteps``' default: a recipe's budget is hours on two
        cores); ``True``, the recipe's budget too (the whole recipe); ``False``, no recipe (the
        defaults of :class:`RunConfig`, SB3's hyperparameters). With a recipe the action head
        starts at zero unless ``zero_init`` is given; without, a residual agent's does. A residual
        run evaluates its start (the base law) as a candidate of model selection unless
        ``evaluate_start`` is given; a residual on-policy run with a recipe on a suite task also
        starts with :data:`RESIDUAL_LOG_STD_INIT` (unless ``hp`` gives ``log_std_init``) and
        critic warm-up for its first :data:`RESIDUAL_CRITIC_WARMUP_ROLLOUTS` rollouts (``critic_warmup``
        in env steps, unless given).
        A ``ValueError`` naming the setting if one is unknown or a recipe cannot be read."""
        from agents.config import parse_overrides

        settings = dict(settings)
        use_recipe = settings.pop("recipe", None)
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(settings) - names)
        if unknown:
            raise ValueError(f"unknown run settings {unknown} (the settings are {sorted(names)})")
        defaults = cls()
        algo = settings.get("algo", defaults.algo)
        env = settings.get("env", defaults.env)
        residual = settings.get("residual", defaults.residual)
        from agents.config import ALGORITHMS

        if algo not in ALGORITHMS:
            raise ValueError(f"--algo must be one of {sorted(ALGORITHMS)}, got {algo!r}")
        from riser_gym.registration import check_task_id

        check_task_id(env)  # the residual ids wrap these; a run's residual flag does it
        from riser_gym.registration import registered_kwargs

        # the residual's safe start (RESIDUAL_LOG_STD_INIT): on-policy, on a suite task
        safe_start = residual and algo in ON_POLICY and registered_kwargs(env).get("scenario") is not None
        values = dict(settings)
        hyperparameters: dict = {}
        source = None
        if use_recipe is not False:
            from agents.recipes import load_recipe

            try:
                recipe = load_recipe(algo, env, residual)
            except ValueError as error:
                raise ValueError(f"--recipe: {error}") from None
            source = recipe.source
            for key, value in recipe.items():
                if key in ("hyperparameters", "task_kwargs") or key in settings:
                    continue
                if key == "timesteps" and use_recipe is None:
                    continue  # the quick budget unless the whole recipe is asked for
                values[key] = value
            hyperparameters.update(recipe["hyperparameters"])
            if recipe.get("task_kwargs"):  # the entry's task kwargs, those given winning key by key
                values["env_kwargs"] = {**recipe["task_kwargs"], **dict(settings.get("env_kwargs") or {})}
            values.setdefault("zero_init", True)
            if safe_start:
                hyperparameters["log_std_init"] = RESIDUAL_LOG_STD_INIT
        values.setdefault("zero_init", residual)
        values.setdefault("evaluate_start", residual)
        if isinstance(hp, Mapping):
            hp = [f"{key}={_hp_text(value)}" for key, value in hp.items()]
        hyperparameters.update(parse_overrides(algo, list(hp)))
        if use_recipe is not False and safe_start and "n_steps" in hyperparameters:
            rollout = values.get("n_envs", defaults.n_envs) * hyperparameters["n_steps"]
            values.setdefault("critic_warmup", RESIDUAL_CRITIC_WARMUP_ROLLOUTS * rollout)
        values["hyperparameters"] = hyperparameters
        values["recipe"] = source
        values.setdefault("out", default_out(algo, env, residual, values.get("seed", defaults.seed)))
        return cls(**values)

    @classmethod
    def from_recipe(cls, algo: str, env: str, residual: bool = False, **settings) -> RunConfig:
        """The whole recipe of ``algo`` for ``env`` (its budget too), ``settings`` winning."""
        return cls.from_settings({"algo": algo, "env": env, "residual": residual, "recipe": True, **settings})

    # ------------------------------------------------------------------ checks
    def check(self) -> None:
        """Every setting in its range, the task's kwargs built and stepped once: else a
        ``ValueError`` of one line naming the parameter (its ``train.py`` flag) and its range."""
        from agents.config import ALGORITHMS, PRIVILEGED_CRITIC, check_hyperparameters
        from agents.factory import check_env_id, check_task_kwargs, require_algorithm
        from baselines.residual import BASE_LAWS
        from riser_gym.extras import MissingExtra

        if self.algo not in ALGORITHMS:
            raise ValueError(f"--algo must be one of {sorted(ALGORITHMS)}, got {self.algo!r}")
        try:
            require_algorithm(self.algo)
        except MissingExtra as error:
            raise ValueError(str(error)) from None
        check_env_id(self.env)
        if not isinstance(self.env_kwargs, dict):
            raise ValueError(f"--env-kwargs must be a JSON object, got {self.env_kwargs!r}")
        try:
            check_training_split(self.env_kwargs)
            check_task_kwargs(self.env, self.env_kwargs)
        except ValueError as error:
            raise ValueError(f"--env-kwargs: {error}") from None
        checks = [
            (self.base in BASE_LAWS, f"--base must be one of {sorted(BASE_LAWS)}, got {self.base!r}"),
            (_whole(self.timesteps) and self.timesteps >= 1, f"--timesteps must be >= 1, got {self.timesteps}"),
            (_whole(self.n_envs) and self.n_envs >= 1, f"--n-envs must be >= 1, got {self.n_envs}"),
            (
                _whole(self.seed) and _whole(self.n_envs) and 0 <= self.seed <= VALIDATION_SEED - self.n_envs,
                f"--seed must be in [0, {VALIDATION_SEED - self.n_envs}] (its {self.n_envs} envs are seeded "
                f"seed, seed + 1, ...: training seeds, below the validation seeds {VALIDATION_SEED}+), got {self.seed}",
            ),
            (_finite(self.alpha) and 0.0 <= self.alpha <= 1.0, f"--alpha must be in [0, 1], got {self.alpha}"),
            (
                _finite(self.smoothing) and 0.0 <= self.smoothing < 1.0,
                f"--smoothing must be in [0, 1), got {self.smoothing}",
            ),
            (_whole(self.history) and self.history >= 1, f"--history must be >= 1, got {self.history}"),
            (
                not self.privileged_critic or self.algo in PRIVILEGED_CRITIC,
                f"--privileged-critic needs --algo one of {list(PRIVILEGED_CRITIC)}, got {self.algo}",
            ),
            (
                _finite(self.rate_penalty) and self.rate_penalty >= 0.0,
                f"--rate-penalty must be a finite number >= 0, got {self.rate_penalty}",
            ),
            (
                _whole(self.action_repeat) and self.action_repeat >= 1,
                f"--action-repeat must be >= 1, got {self.action_repeat}",
            ),
            (not self.action_ramp or self.action_repeat > 1, "--action-ramp needs --action-repeat > 1"),
            (
                _finite(self.action_scale) and 0.0 < self.action_scale <= 1.0,
                f"--action-scale must be in (0, 1], got {self.action_scale}",
            ),
            (
                self.action_scale == 1.0 or not self.residual,
                "--action-scale needs --no-residual (a residual's size is --alpha)",
            ),
            (
                self.action_repeat == 1 or not self.residual,
                "--action-repeat needs --no-residual (a residual's base law acts every period)",
            ),
            (
                _whole(self.eval_freq)
                and self.eval_freq >= 1
                and _whole(self.checkpoint_freq)
                and self.checkpoint_freq >= 1,
                "--eval-freq and --checkpoint-freq must be >= 1",
            ),
            (
                _whole(self.critic_warmup) and self.critic_warmup >= 0,
                f"--critic-warmup must be an integer >= 0, got {self.critic_warmup}",
            ),
            (
                self.critic_warmup == 0 or self.algo in ON_POLICY,
                f"--critic-warmup needs an on-policy algorithm ({', '.join(ON_POLICY)}), got {self.algo}",
            ),
            (
                _whole(self.eval_episodes) and self.eval_episodes >= 1,
                f"--eval-episodes must be >= 1, got {self.eval_episodes}",
            ),
        ]
        for ok, message in checks:
            if not ok:
                raise ValueError(message)
        known = {f.name for f in dataclasses.fields(ALGORITHMS[self.algo])}
        unknown = sorted(set(self.hyperparameters) - known)
        if unknown:
            raise ValueError(f"--hp {unknown[0]} is not a hyperparameter of {self.algo} (one of {sorted(known)})")
        check_hyperparameters(self.algo, self.hyperparameters)

    # ------------------------------------------------------------------ config.json
    def to_dict(self) -> dict:
        """The JSON document of ``config.json`` (``versions`` and ``command`` where recorded)."""
        values = dataclasses.asdict(self)
        for key in ("versions", "command"):
            if values[key] is None:
                del values[key]
        return values

    def save(self, run_dir: str | Path) -> None:
        """Write ``config.json`` into ``run_dir`` atomically."""
        from agents.checkpoints import atomic_write_text
        from agents.rundir import CONFIG

        atomic_write_text(Path(run_dir) / CONFIG, json.dumps(self.to_dict(), indent=1))

    @classmethod
    def from_dict(cls, config: Mapping, path: str | Path = "config.json") -> RunConfig:
        """The run of a ``config.json`` document (checked by :func:`agents.rundir.check_run_config`),
        older files migrated: a field they lack takes the value those runs had (the defaults of
        its time: ``zero_init`` was the residual flag, ``critic_warmup`` 0 and ``evaluate_start``
        false), a recipe named ``ppo.yml: <entry>`` is
        ``agents/hyperparams/ppo.yml#<entry>``, and entries no run field holds are dropped."""
        from agents.rundir import check_run_config

        config = dict(check_run_config(dict(config) if isinstance(config, Mapping) else config, path))
        config.setdefault("zero_init", config["residual"])
        config.setdefault("critic_warmup", 0)
        config.setdefault("evaluate_start", False)
        recipe = config.get("recipe")
        if isinstance(recipe, str) and ": " in recipe and "#" not in recipe:
            file, entry = recipe.split(": ", 1)
            config["recipe"] = f"agents/hyperparams/{file}#{entry}"
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{key: value for key, value in config.items() if key in names})

    @classmethod
    def load(cls, run_dir: str | Path) -> RunConfig:
        """The run in ``run_dir`` (its ``config.json``, :meth:`from_dict`); a ``ValueError``
        naming the file and the field if it is not a run's config."""
        from agents.rundir import CONFIG, read_run_config

        return cls.from_dict(read_run_config(run_dir), Path(run_dir) / CONFIG)


def default_out(algo: str, env: str, residual: bool, seed: int) -> str:
    """A run's directory when none is given: ``runs/<algo>[-residual]-<env>-s<seed>``."""
    return f"runs/{algo}{'-residual' if residual else ''}-{env}-s{seed}"


def _hp_text(value) -> str:
    """A hyperparameter's value as ``--hp`` writes it."""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, (list, tuple)):
        return ",".join(map(str, value))
    return str(value)


def _finite(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _whole(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)
