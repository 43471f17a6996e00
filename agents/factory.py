"""Build the training/evaluation env stack, the SB3 models, and load any policy by name."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from stable_baselines3 import PPO, SAC, TD3
from stable_baselines3.common.noise import NormalActionNoise
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper, VecFrameStack, VecMonitor, VecNormalize

from agents.config import ALGORITHMS, POLICIES, SBX_ALGORITHMS
from agents.residual import ResidualVecEnv
from agents.rundir import CONFIG
from agents.threads import single_threaded_learner
from baselines.residual import BASE_LAWS, base_law_class
from riser_gym.checks import check_integer

__all__ = [
    "ALGORITHM_CLASSES",
    "algorithm_class",
    "evaluation_policy",
    "evaluation_stack",
    "POLICY_NAMES",
    "RatePenaltyVecEnv",
    "check_env_id",
    "check_task_kwargs",
    "load_model",
    "load_policy",
    "make_model",
    "make_vec_env",
    "model_files",
    "read_run_config",
    "require_algorithm",
    "zero_init_action_head",
]

#: The agent-side transforms' SB3 shells (:mod:`riser_gym.envs.sb3_transforms`), imported on first
#: use: importing this module does not import the simulator (and numba).
_TRANSFORMS = ("ActionRepeatPolicy", "ActionScaleVecEnv", "PreviousActionVecEnv")


def __getattr__(name: str):
    if name in _TRANSFORMS:
        from riser_gym.envs import sb3_transforms

        return getattr(sb3_transforms, name)
    raise AttributeError(f"module 'agents.factory' has no attribute {name!r}")


ALGORITHM_CLASSES = {"ppo": PPO, "sac": SAC, "td3": TD3}
#: Algorithms of optional packages, imported when first used: ``{name: (module, class, extra)}``
#: (the extra of ``pyproject.toml`` that installs the module, :data:`riser_gym.extras.EXTRAS`).
OPTIONAL_ALGORITHMS = {
    "ppo_lstm": ("sb3_contrib", "RecurrentPPO", "rl"),
    **{algo: ("sbx", name, "jax") for algo, name in zip(SBX_ALGORITHMS, ("SAC", "TQC", "CrossQ"), strict=True)},
}


def require_algorithm(algo: str) -> None:
    """A :class:`riser_gym.extras.MissingExtra` of one line naming the extra (``pip install -e
    ".[jax]"``) if ``algo``'s package is not installed."""
    from riser_gym.extras import require

    if algo in OPTIONAL_ALGORITHMS:
        require(OPTIONAL_ALGORITHMS[algo][2], what=f"--algo {algo}")


def _cache_jax_programs() -> None:
    """Keep JAX's compiled programs on disk (``$XDG_CACHE_HOME/riser-gym/jax``, unless
    ``JAX_COMPILATION_CACHE_DIR`` names another place), as numba's kernels are: every train.py,
    evaluate.py and sweep process of an SBX agent compiles the same programs, which took ~20 s of
    each process's start on 2 loaded cores and half of that from the cache."""
    import os

    import jax

    if not jax.config.jax_compilation_cache_dir:
        cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "riser-gym" / "jax"
        jax.config.update("jax_compilation_cache_dir", str(cache))
    if "JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS" not in os.environ:
        jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)  # the networks' small programs too


def algorithm_class(algo: str):
    """The SB3 (or sb3-contrib, or SBX) class of ``algo``."""
    if algo in ALGORITHM_CLASSES:
        return ALGORITHM_CLASSES[algo]
    if algo in OPTIONAL_ALGORITHMS:
        import importlib

        require_algorithm(algo)
        module, name, _ = OPTIONAL_ALGORITHMS[algo]
        if module == "sbx":
            _cache_jax_programs()
        return getattr(importlib.import_module(module), name)
    raise ValueError(f"algo must be one of {sorted([*ALGORITHM_CLASSES, *OPTIONAL_ALGORITHMS])}, got {algo!r}")


def load_model(algo: str, path: str | Path, **kwargs):
    """The ``algo`` model saved at ``path`` (``kwargs``: SB3's ``load``'s), on the CPU. SBX saves
    an actor apart from the policy whose exploration noise its ``reset_noise`` resamples, so a
    loaded SBX actor would resample a copy's and a resumed run explore otherwise: it is linked
    back to the policy."""
    model = algorithm_class(algo).load(path, device="cpu", **kwargs)
    if algo in SBX_ALGORITHMS:
        model.actor.reset_noise = model.policy.reset_noise
    return model


#: The model-based baselines by name (the one name table, :data:`baselines.residual.BASE_LAWS`).
POLICY_NAMES = {name: base_law_class(name) for name in BASE_LAWS}


def check_env_id(env_id: str) -> None:
    """A clear error for an env id that is not a registered riser task."""
    from riser_gym.registration import check_task_id

    check_task_id(env_id)


def task_config(env_id: str, env_kwargs: dict | None = None):
    """The :class:`riser_gym.envs.task.TaskConfig` that ``gym.make(env_id, **env_kwargs)`` builds
    (its registered kwargs and time limit, then ``env_kwargs``), without building the env."""
    from riser_gym.envs.task import TaskConfig
    from riser_gym.registration import made_kwargs

    return TaskConfig(**made_kwargs(env_id, env_kwargs))


def check_task_kwargs(env_id: str, env_kwargs: dict) -> None:
    """The task's own checks of its keyword arguments (every number has its range there), then
    one reset and one step of a single env, so that nothing the task accepts can fail only once
    a run or an evaluation has written its first file. A ``ValueError`` of one line."""
    from riser_gym.envs.sb3 import make_sb3_vec_env

    if not isinstance(env_kwargs, dict):
        raise ValueError(f"env kwargs must be a JSON object, got {json.dumps(env_kwargs)}")
    key = (env_id, json.dumps(env_kwargs, sort_keys=True, default=repr))
    if key in _CHECKED_TASK_KWARGS:  # a sweep checks the same kwargs for each of its trials
        return
    try:
        venv = make_sb3_vec_env(env_id, 1, **env_kwargs)
    except TypeError as error:  # an unknown keyword
        raise ValueError(str(error)) from None
    try:
        venv.reset()
        venv.step(np.zeros((1, *venv.action_space.shape), dtype=venv.action_space.dtype))
    except Exception as error:  # noqa: BLE001 (any failure of the task's first step is the kwargs')
        lines = str(error).strip().splitlines()
        raise ValueError(
            f"{json.dumps(env_kwargs)}: the task fails at its first step ({type(error).__name__}: "
            f"{lines[0] if lines else ''})"
        ) from None
    finally:
        venv.close()
    _CHECKED_TASK_KWARGS.add(key)


#: ``(env id, kwargs as JSON)`` that :func:`check_task_kwargs` passed in this process.
_CHECKED_TASK_KWARGS: set[tuple[str, str]] = set()


def make_vec_env(
    env_id: str,
    n_envs: int,
    env_kwargs: dict | None = None,
    residual: bool = False,
    alpha: float = 0.2,
    history: int = 1,
    normalize: bool = False,
    smoothing: float = 0.0,
    normalize_stats: str | Path | None = None,
    base: str = "adaptive",
    normalize_reward: bool = False,
    gamma: float = 0.99,
    action_repeat: int = 1,
    monitor: bool = False,
    previous_action: bool = False,
    rate_penalty: float = 1.0,
    action_ramp: bool = False,
    action_scale: float = 1.0,
    info_keys: Sequence[str] | None = None,
    privileged_critic: bool = False,
    privileged_state: bool = False,
    privileged_size: int | None = None,
) -> VecEnv:
    """The SB3 VecEnv an agent trains or is evaluated on: the native batched adapter,
    optionally the residual wrapper on top of the adaptive law, optionally running
    observation normalisation (``VecNormalize``, observations only: the reward is the
    benchmark's score and stays as it is), optionally a stack of the last ``history``
    observations (boundary-only sensing makes the task partially observed).

    ``normalize_stats``: a saved ``VecNormalize`` (``.pkl``) whose statistics are loaded and
    frozen, for evaluation. ``base`` names the baseline the residual corrects (the paper's
    adaptive law by default; any name of :data:`POLICY_NAMES`). ``normalize_reward`` scales the
    reward by a running estimate of the std of the ``gamma``-discounted return (``VecNormalize``),
    for training only: every evaluation env is built without it and scores the raw reward.
    ``action_repeat``: control periods per agent step
    (:class:`riser_gym.envs.sb3_transforms.ActionRepeatVecEnv`), for training; an evaluation runs
    the 0.1 s task with :class:`ActionRepeatPolicy` instead; ``action_ramp`` ramps each action in
    from the previous one over its periods instead of holding it. ``monitor`` records
    each episode's raw return (minus the score) and length under the training policy
    (``VecMonitor``, inside any normalisation: SB3 logs them as ``rollout/ep_rew_mean``).
    ``rate_penalty`` (training only, like ``normalize_reward``): the reward the agent learns from
    charges the rate cost this many times (:class:`RatePenaltyVecEnv`, above the monitor, which
    keeps the score). ``action_scale`` in (0, 1]: a from-scratch agent's unit action is this
    fraction of the force limits (:class:`ActionScaleVecEnv`, below the previous action the agent
    observes; in training and evaluation alike). ``info_keys``: the task's info entries the per-env
    infos carry (all by default; :class:`riser_gym.envs.sb3.RiserVesselSB3VecEnv`), to which
    the ``rate_penalty`` adds the ``rate_cost`` it reads. ``privileged_critic``: the observation
    is followed by the simulator's true state (:class:`agents.privileged.PrivilegedStateVecEnv`)
    where ``privileged_state`` (training), by NaN in its place otherwise
    (:class:`agents.privileged.SensorsOnlyVecEnv`: the actor reads the sensors only), as many as
    ``privileged_size`` (the state the policy was trained with: a test split's longer delay line
    makes the task's own longer; ``None``: the task's own)."""
    from riser_gym.envs.sb3 import make_sb3_vec_env
    from riser_gym.envs.sb3_transforms import ActionScaleVecEnv, PreviousActionVecEnv
    from riser_gym.wrappers import check_action_scale

    check_env_id(env_id)
    if residual and action_repeat != 1:
        # the base law must act every control period; a held residual would hold the law too
        raise ValueError(
            f"action_repeat must be 1 for a residual agent (its base law acts every period), got {action_repeat}"
        )
    check_integer("history", history, 1)
    if check_action_scale(action_scale) != 1.0 and residual:
        raise ValueError(f"action_scale must be 1 for a residual agent (its size is alpha), got {action_scale}")
    venv: VecEnv = make_sb3_vec_env(
        env_id,
        num_envs=n_envs,
        action_repeat=action_repeat,
        action_ramp=action_ramp,
        info_keys=info_keys if info_keys is None or rate_penalty == 1.0 else (*info_keys, "rate_cost"),
        **(env_kwargs or {}),
    )
    if monitor:
        venv = VecMonitor(venv)
    if rate_penalty != 1.0:
        venv = RatePenaltyVecEnv(venv, rate_penalty)
    if base not in POLICY_NAMES:
        raise ValueError(f"base must be one of {sorted(POLICY_NAMES)}, got {base!r}")
    if residual:
        venv = ResidualVecEnv(venv, alpha=alpha, smoothing=smoothing, base=POLICY_NAMES[base].from_env(venv))
    if action_scale != 1.0:
        venv = ActionScaleVecEnv(venv, action_scale)
    if previous_action:
        venv = PreviousActionVecEnv(venv)
    if history > 1:  # below the normaliser: off-policy agents store its original (stacked) obs
        venv = VecFrameStack(venv, n_stack=history)
    if privileged_critic:  # above the agent's own observation transforms: they are the sensor part
        from agents.privileged import PrivilegedStateVecEnv, SensorsOnlyVecEnv, adapter_of, privileged_state_size

        if privileged_state:
            venv = PrivilegedStateVecEnv(venv)
        else:
            size = privileged_state_size(adapter_of(venv).task) if privileged_size is None else privileged_size
            venv = SensorsOnlyVecEnv(venv, size)
    elif privileged_state:
        raise ValueError("privileged_state needs privileged_critic (the state is the privileged critic's input)")
    if (normalize or normalize_reward) and normalize_stats is not None:
        venv = VecNormalize.load(str(normalize_stats), venv)
        venv.training = False
        venv.norm_reward = normalize_reward  # a saved file may have it on; evaluation never does
    elif normalize or normalize_reward:
        venv = VecNormalize(venv, norm_obs=normalize, norm_reward=normalize_reward, clip_obs=10.0, gamma=gamma)
    return venv


class RatePenaltyVecEnv(VecEnvWrapper):
    """A training reward that charges the task's rate cost ``factor`` times (``factor - 1``
    times more than the task): ``reward - (factor - 1) * info["rate_cost"]``. A smoothness
    regulariser for agents whose learned policies chatter (the rate cost is the only part of
    the score that sees it); the score, and every evaluation, stay the task's."""

    def __init__(self, venv: VecEnv, factor: float) -> None:
        from riser_gym.checks import check_number

        super().__init__(venv)
        self.factor = check_number("rate_penalty", factor, 0.0)

    def reset(self) -> np.ndarray:
        return self.venv.reset()

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        extra = np.array([info["rate_cost"] for info in infos], dtype=np.float64)
        return obs, (rewards - (self.factor - 1.0) * extra).astype(rewards.dtype), dones, infos


def zero_init_action_head(model) -> None:
    """Zero the last layer of the policy's action mean, so that the untrained policy outputs 0.

    For residual RL this starts training exactly at the base law (a random head would add a
    random constant force of up to ``alpha`` times the limits); the head's gradient is not zero,
    so learning starts at once (residual policy learning, Silver et al. 2018)."""
    if hasattr(model.policy, "actor_state"):  # SBX: a flax actor
        _zero_init_sbx_mean(model)
        return
    import torch

    if hasattr(model.policy, "action_net"):  # PPO and RecurrentPPO
        head = model.policy.action_net
    else:  # SAC: Linear (or Sequential(Linear, Hardtanh) with gSDE); TD3: Sequential(..., Linear, Tanh)
        head = model.actor.mu
    if isinstance(head, torch.nn.Sequential):
        head = [layer for layer in head if isinstance(layer, torch.nn.Linear)][-1]
    with torch.no_grad():
        head.weight.zero_()
        head.bias.zero_()
    if isinstance(model, TD3):
        model.actor_target.load_state_dict(model.actor.state_dict())


def _zero_init_sbx_mean(model) -> None:
    """Zero the Dense layer of an SBX actor's mean (the first after its hidden layers; the one
    after it is the log std's): the tanh of a zero mean is the zero action."""
    import jax
    import jax.numpy as jnp

    state = model.policy.actor_state
    nested = "params" in state.params  # SAC and TQC keep flax's whole variables dict, CrossQ its params
    layers = state.params["params"] if nested else state.params
    mean = f"Dense_{len(model.policy.net_arch_pi)}"
    layers = {**layers, mean: jax.tree.map(jnp.zeros_like, layers[mean])}
    model.policy.actor_state = state.replace(params={**state.params, "params": layers} if nested else layers)


def make_model(
    algo: str,
    venv: VecEnv,
    hyperparameters: dict,
    seed: int,
    tensorboard_log: str | None,
    zero_init: bool = False,
):
    """An SB3 model of ``algo`` with ``hyperparameters`` (see :mod:`agents.config`); with
    ``zero_init`` its untrained deterministic action is zero (:func:`zero_init_action_head`).
    Training runs single-threaded (:func:`agents.threads.single_threaded_learner`) with Adam's ``foreach``
    updates (the same numbers as its per-tensor loop). A ``venv`` with the privileged state
    (:class:`agents.privileged.PrivilegedStateVecEnv`) gets the algorithm's privileged-critic policy."""
    if algo not in ALGORITHMS:
        raise ValueError(f"algo must be one of {sorted(ALGORITHMS)}, got {algo!r}")
    hp = dict(hyperparameters)
    single_threaded_learner()
    # the hyperparameters that are policy keywords (those not given are SB3's); foreach: one call
    # per update for all of a network's tensors instead of a Python loop over them (torch's Adam;
    # SBX's optax updates are compiled whole)
    policy_kwargs = {} if algo in SBX_ALGORITHMS else {"optimizer_kwargs": {"foreach": True}}
    if "net_arch" in hp:
        policy_kwargs["net_arch"] = list(hp.pop("net_arch"))
    if "critic_net_arch" in hp:  # CrossQ: the actor's (SBX's default [256, 256] if not given) and the critics'
        policy_kwargs["net_arch"] = {
            "pi": policy_kwargs.get("net_arch", [256, 256]),
            "qf": list(hp.pop("critic_net_arch")),
        }
    if "n_quantiles" in hp:
        policy_kwargs["n_quantiles"] = hp.pop("n_quantiles")
    if algo in SBX_ALGORITHMS and not str(hp.get("ent_coef", "auto")).startswith("auto"):
        hp["ent_coef"] = float(hp["ent_coef"])  # SBX takes a fixed coefficient as a float only
    if "log_std_init" in hp:
        policy_kwargs["log_std_init"] = hp.pop("log_std_init")
    if hp.pop("squash_output", False):
        policy_kwargs["squash_output"] = True
    if algo == "ppo_lstm":
        for key in ("lstm_hidden_size", "n_lstm_layers"):
            if key in hp:
                policy_kwargs[key] = hp.pop(key)
        if "shared_lstm" in hp:
            shared = hp.pop("shared_lstm")
            policy_kwargs.update(shared_lstm=shared, enable_critic_lstm=not shared)
    if algo == "td3" and "action_noise_std" in hp:
        sigma = hp.pop("action_noise_std")
        n_actions = venv.action_space.shape[0]
        hp["action_noise"] = NormalActionNoise(np.zeros(n_actions), sigma * np.ones(n_actions))
    from agents.privileged import privileged_layer, privileged_policy

    policy = POLICIES[algo]
    privileged = privileged_layer(venv)
    if privileged is not None:
        policy = privileged_policy(algo)
        policy_kwargs["sensor_dim"] = privileged.sensor_dim
    model = algorithm_class(algo)(
        policy,
        venv,
        policy_kwargs=policy_kwargs,
        seed=seed,
        tensorboard_log=tensorboard_log,
        device="cpu",
        verbose=0,
        **hp,
    )
    if zero_init:
        zero_init_action_head(model)
    return model


def read_run_config(run_dir: str | Path) -> dict:
    """The run's checked ``config.json`` (:func:`agents.rundir.read_run_config`): a
    ``ValueError`` naming the file and the field if it is not a run's config."""
    from agents.rundir import read_run_config as read

    return read(run_dir)


def model_files(name: str | Path) -> tuple[Path, Path, Path | None]:
    """``(run_dir, model_zip, normaliser_or_None)`` of a ``train.py`` run directory (its best
    policy, :meth:`agents.rundir.RunDir.best_policy`) or of an SB3 model zip inside a run
    directory, with clear errors when the run's ``config.json`` or a normaliser the run needs is
    missing."""
    from agents.rundir import RunDir

    path = Path(name)
    if path.suffix == ".zip":
        if not path.is_file():
            raise ValueError(f"no model zip {path}")
        run_dir, model = path.parent, path
        if not (run_dir / CONFIG).is_file():
            raise ValueError(
                f"{path} needs the config.json of its run beside it (in {run_dir}) to rebuild the "
                "env stack it was trained on"
            )
    elif path.is_dir():
        run_dir, model = path, None
        read_run_config(run_dir)
    elif len(path.parts) > 1 or str(name).startswith((".", "~")):  # a path, not a baseline's name
        raise ValueError(f"no run directory {path} (a policy that is a path names a train.py run directory)")
    else:
        raise ValueError(
            f"policy must be one of {sorted(POLICY_NAMES)}, a train.py run directory or an SB3 model "
            f"zip, got {str(name)!r}"
        )
    model_path, stats = RunDir(run_dir).best_policy(model)
    return run_dir, model_path, stats


def evaluation_policy(model, config):
    """The policy that runs ``model`` of the run ``config`` (a :class:`agents.run.RunConfig`) on
    the 0.1 s task: the model itself, or under action repeat :class:`ActionRepeatPolicy`, which
    decides, holds and ramps as training did."""
    if config.action_repeat > 1:
        from riser_gym.envs.sb3_transforms import ActionRepeatPolicy

        return ActionRepeatPolicy(model, config.action_repeat, config.action_ramp)
    return model


def evaluation_stack(
    model, config, n_envs: int, env_id: str | None = None, env_kwargs: dict | None = None, normalize_stats=None
):
    """``(policy, venv)`` that score ``model`` of the run ``config`` on ``n_envs`` envs of
    ``env_id`` (the run's by default) with ``env_kwargs`` (the run's by default): the run's
    agent-side stack without its training-only parts, and :func:`evaluation_policy`. The one
    builder of the periodic evaluation (:class:`agents.callbacks.RunCallback`) and of
    ``evaluate.py`` (:func:`load_policy`); ``normalize_stats``: a saved normaliser to load."""
    privileged_size = None
    if config.privileged_critic:
        from agents.privileged import trained_state_size

        privileged_size = trained_state_size(model)
    venv = make_vec_env(
        env_id or config.env,
        n_envs,
        config.env_kwargs if env_kwargs is None else env_kwargs,
        normalize_stats=normalize_stats,
        privileged_size=privileged_size,
        **config.agent_stack,
    )
    return evaluation_policy(model, config), venv


def load_policy(name: str, env_id: str, n_envs: int, env_kwargs: dict | None = None):
    """``(policy, venv)`` for a baseline name (``zero, pd, sgn, adaptive, ...``), a run directory
    of ``train.py`` or an SB3 model zip in one (:func:`model_files`), with the env stack the
    policy expects."""
    from agents.run import RunConfig

    if name in POLICY_NAMES:
        venv = make_vec_env(env_id, n_envs, env_kwargs)
        return POLICY_NAMES[name].from_env(venv), venv
    if (Path(name) / "apg.json").is_file():  # a policy trained through the model (agents/apg.py)
        from agents.apg import APGPolicy

        venv = make_vec_env(env_id, n_envs, env_kwargs)
        return APGPolicy.load(name, venv), venv
    run_dir, model_path, stats = model_files(name)
    config = RunConfig.load(run_dir)
    model = load_model(config.algo, model_path)
    merged_kwargs = {**config.env_kwargs, **(env_kwargs or {})}
    return evaluation_stack(model, config, n_envs, env_id, merged_kwargs, normalize_stats=stats)
