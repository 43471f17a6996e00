"""Registration of the riser-vessel environments with Gymnasium.

Called on ``import riser_gym``; ``gym.make("riser_gym:RiserVessel3D-v1")`` imports the
package first and so also works in a fresh process. The ``-v0`` ids (which scored a crashed
episode on its partial sum) are gone; ``CHANGELOG.md`` says what changed. Every kwarg is JSON-safe (names and
numbers), so specs survive pickling and subprocesses.
"""

from __future__ import annotations

import gymnasium as gym

__all__ = [
    "ENV_IDS",
    "REGISTERED_ID",
    "RESIDUAL_ENV_IDS",
    "check_registered_kwargs",
    "check_task_id",
    "made_kwargs",
    "register_envs",
    "registered_kwargs",
    "suite_env_ids",
    "task_ids",
]

#: Default episode: 100 s at the default control period of 0.1 s (also the horizon a crash is
#: charged to, :data:`riser_gym.envs.task.DEFAULT_EPISODE_STEPS`).
MAX_EPISODE_STEPS = 1000
#: Sensor noise of the random task: laser displacement sensors [m] and inclinometers [rad].
RANDOM_TASK_NOISE = {"displacement_noise": 1e-3, "slope_noise": 1e-5}

ENV_IDS = {
    "RiserVessel3D-v1": {},
    "RiserVessel3DRandom-v1": {"domain_randomization": True, **RANDOM_TASK_NOISE},
}


#: The same tasks for residual RL in any library: the agent's action corrects the paper's
#: adaptive law (``baselines.residual.ResidualWrapper``; kwargs ``alpha``, ``base``,
#: ``smoothing`` and the task's). Single envs; ``gym.make_vec`` runs them in ``SyncVectorEnv``.
#: Each wraps the base task of :data:`RESIDUAL_OF`, whose fixed kwargs it checks.
RESIDUAL_OF = {
    "RiserVessel3DResidual-v1": "RiserVessel3D-v1",
    "RiserVessel3DRandomResidual-v1": "RiserVessel3DRandom-v1",
}
RESIDUAL_ENV_IDS = {env_id: dict(ENV_IDS[base]) for env_id, base in RESIDUAL_OF.items()}


#: The task every suite task adds its scenario to (:mod:`riser_gym.scenarios`).
SUITE_BASE_ID = "RiserVessel3DRandom-v1"


def suite_env_ids(version: int | None = None) -> dict[str, dict]:
    """The task suite's ids and their registered kwargs (:mod:`riser_gym.scenarios`): the
    random task's, plus the scenario and level, and for version 2 ``suite_version=2`` (version
    1's kwargs are those its results were recorded with). ``version``: 1 or 2; ``None``, both
    (v1's ids first)."""
    from riser_gym import scenarios

    base = ENV_IDS[SUITE_BASE_ID]
    out = {}
    for v in scenarios.VERSIONS if version is None else (version,):
        tag = {} if v == 1 else {SUITE_VERSION: v}
        for scenario, levels in scenarios.suite(v).items():
            for level, env_id in levels.items():
                out[env_id] = {**base, "scenario": scenario, "level": level, **tag}
    return out


def task_ids() -> tuple[str, ...]:
    """Every riser task id an agent trains on: the base tasks of :data:`ENV_IDS`, then the suite's
    (the residual ids wrap the base tasks; ``train.py --residual`` wraps any of these)."""
    return (*ENV_IDS, *suite_env_ids())


#: The kwarg every riser task id registers with its own name (``gym.make`` passes it to the task):
#: the task then refuses kwargs that would make it another task under that id
#: (:func:`check_registered_kwargs`).
REGISTERED_ID = "registered_id"
#: The kwarg naming the suite's version whose tables a scenario's level reads (1 where absent).
SUITE_VERSION = "suite_version"
#: The kwargs that say which scenario a task is: an id without them is a base task (no scenario).
SCENARIO_KWARGS = ("scenario", "level", SUITE_VERSION)
#: What an id without them fixes them to: no scenario, no level, suite version 1.
_SCENARIO_DEFAULTS = {"scenario": None, "level": None, SUITE_VERSION: 1}


def registered_kwargs(env_id: str) -> dict:
    """The kwargs that define the riser task ``env_id`` (:func:`task_ids`; a fresh dict, without
    :data:`REGISTERED_ID`): what ``gym.make(env_id)`` builds with no kwargs of its own."""
    check_task_id(env_id)
    return dict({**ENV_IDS, **suite_env_ids()}[env_id])


def made_kwargs(env_id: str, kwargs: dict | None = None) -> dict:
    """The task kwargs ``gym.make(env_id, **kwargs)`` passes (its registered time limit and
    kwargs, :data:`REGISTERED_ID` included, then ``kwargs``): what the SB3 adapter and a
    :class:`~riser_gym.envs.task.TaskConfig` of the same task are built from."""
    spec = gym.spec(env_id.split(":")[-1])
    return {"max_episode_steps": spec.max_episode_steps, **spec.kwargs, **(kwargs or {})}


def check_registered_kwargs(env_id: str, given: dict) -> None:
    """A one-line ``ValueError`` where ``given`` (a task's kwargs, as passed) changes a kwarg that
    ``env_id``'s registration fixes: its registered kwargs, and for every id its scenario, level
    and suite version (a base task has no scenario nor level; a v1 id and a base task version 1).
    ``gym.make(<suite id>, scenario="heave")`` would otherwise build another
    task under the id, and every result recorded under it would be wrong. Kwargs the registration
    leaves free (``split``, ``n_elements``, the weights, ...) are not checked here."""
    fixed = {**_SCENARIO_DEFAULTS, **registered_kwargs(env_id)}
    for name, value in fixed.items():
        if name in given and given[name] != value:
            raise ValueError(
                f"{env_id} fixes {name}={value!r}, got {name}={given[name]!r}: another {name} is another task; "
                "make it by its own id (riser_gym.suite() lists them), or build the env class without an id "
                f"(RiserVesselEnv(**riser_gym.registered_kwargs({env_id!r}), {name}=...))"
            )


def check_task_id(env_id: str) -> None:
    """A one-line ``ValueError`` for an id that is not a riser task of :func:`task_ids`."""
    if env_id not in task_ids():
        raise ValueError(
            f"env must be a riser task id: one of {sorted(ENV_IDS)} or a suite task of riser_gym.suite() "
            f"({', '.join(suite_env_ids())}), got {env_id!r}"
        )


def register_envs() -> None:
    """Register every id of :data:`ENV_IDS`, :data:`RESIDUAL_ENV_IDS` and the task suite
    (:func:`suite_env_ids`; idempotent). A task id's kwargs carry its own name
    (:data:`REGISTERED_ID`), which the task checks its kwargs against."""
    for env_id, kwargs in RESIDUAL_ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point="baselines.residual:make_residual_env",
                max_episode_steps=MAX_EPISODE_STEPS,
                kwargs={**kwargs, REGISTERED_ID: RESIDUAL_OF[env_id]},
            )
    for env_id, kwargs in {**ENV_IDS, **suite_env_ids()}.items():
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point="riser_gym.envs.riser_env:RiserVesselEnv",
            vector_entry_point="riser_gym.envs.vector:RiserVesselVectorEnv",
            max_episode_steps=MAX_EPISODE_STEPS,
            kwargs={**kwargs, REGISTERED_ID: env_id},
        )
