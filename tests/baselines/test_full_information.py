"""The full-information references (baselines/full_information.py) read the simulator's true
state, never the observation, and their estimate is that state."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import riser_gym  # noqa: F401  (registers the ids)
from baselines.full_information import REFERENCES, true_state_reader
from baselines.registry import baseline_class
from results.bounds import references_of, task_kwargs

#: The tasks whose references are checked. Not here (their designs take minutes to build on CI's
#: cores): the heave reference (the same mixin on the filter LQG's update feeds) and the wake
#: reference (its frame and wake-state mapping is not yet under test).
TASKS = (
    "RiserVessel3DRandom-v1",
    "RiserSensorFaultsHard-v1",
    "RiserActuatorHard-v1",
    "RiserVIVHard-v2",
    "RiserOffshoreHard-v2",
)


@pytest.mark.parametrize("env_id", TASKS)
def test_a_full_information_reference_never_reads_the_observation(env_id):
    reference_name = references_of(env_id)[1]
    # the sensor-based design the reference is the full-information form of (on VIV v2 not the
    # task's best design, zero control, which reads no observation)
    reference, design = REFERENCES[reference_name], baseline_class(reference_name.removesuffix("_full"))
    vec = gym.make_vec(env_id, num_envs=2, **task_kwargs(env_id))
    observation, _ = vec.reset(seed=20_000)
    honest, fooled = reference.from_env(vec), reference.from_env(vec)
    the_design, the_design_fooled = design.from_env(vec), design.from_env(vec)
    rng = np.random.default_rng(0)
    start, design_differs = np.ones(2, dtype=bool), False
    for _ in range(6):
        noise = rng.uniform(-1.0, 1.0, observation.shape).astype(np.float32)
        action, _ = honest.predict(observation, episode_start=start)
        fooled_action, _ = fooled.predict(noise, episode_start=start)
        np.testing.assert_array_equal(action, fooled_action)  # the observation is not read
        # the test can fail: the sensor-based design does change with the observation
        seen, _ = the_design.predict(observation, episode_start=start)
        blind, _ = the_design_fooled.predict(noise, episode_start=start)
        design_differs |= not np.allclose(seen, blind)
        start[:] = False
        observation, *_ = vec.step(action)
    assert design_differs
    if env_id != "RiserVIVHard-v1":  # in p, q, r (the wake design's estimate is turned back from its frame)
        honest.predict(observation, episode_start=start)
        displacement, velocity, _, _ = true_state_reader(vec)()
        estimate = honest.estimate  # after the latest update: the true state of now
        np.testing.assert_allclose(estimate[:, :, : displacement.shape[-1] - 1], displacement[:, :, 1:], atol=1e-12)
        np.testing.assert_allclose(estimate[:, :, displacement.shape[-1] - 1 :], velocity[:, :, 1:], atol=1e-12)
    vec.close()


def test_a_reference_needs_the_true_state():
    with pytest.raises(ValueError, match="needs true_state"):
        REFERENCES["lqg_full"]()
