"""The v2 VIV cost (``displacement_reference="mean_shape"``): the displacement about the mean
shape, the riser's displacement off its chord less the mean drag's static bow
(:mod:`riser_gym.envs.costs`)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from riser_gym.envs import costs
from riser_gym.envs.task import TaskConfig
from tests.limits import EVALUATION_RTOL

SMALL = 20
V2_VIV = "RiserVIVHard-v2"


def _reset(env_id=V2_VIV, seed=5, **kwargs):
    env = gym.make(env_id, n_elements=SMALL, **kwargs)
    env.reset(seed=seed)
    return env, env.unwrapped.task


def test_static_bow_is_the_pinned_string_parabola_without_bending():
    """A uniform load ``f`` on a string pinned at both ends bows to ``f s (L - s) / (2 T)``; the
    discrete scheme (lumped nodal forces ``f h``) has that parabola exactly at its nodes."""
    n, length, tension, f = 50, 1000.0, 3.0e8, 400.0
    h = length / n
    s = np.linspace(0.0, length, n + 1)
    bow = costs.static_bow(np.full(n + 1, f * h), tension, 0.0, h)
    np.testing.assert_allclose(bow, f * s * (length - s) / (2.0 * tension), rtol=1e-12, atol=1e-15)
    stiff = costs.static_bow(np.full(n + 1, f * h), tension, 1.5e7, h)  # bending stiffens it, slightly
    assert np.all(stiff[1:-1] < bow[1:-1]) and np.all(stiff[1:-1] > 0.99 * bow[1:-1])


def test_a_riser_held_at_its_mean_shape_costs_no_displacement_and_a_vibrating_one_does():
    """At reset the cost's mean shape is the static bow of the drawn current's drag along its
    heading; a riser in that shape plus any chord (a constant top force's static shape) costs
    zero displacement, one with a mode shape added costs its mean square."""
    env, task = _reset()
    bow = task.mean_shape()[0]
    wake = task.sim.wakes[0]
    assert np.max(np.abs(bow)) > 0.01  # a real bow: the drag of about 1 m/s
    np.testing.assert_allclose(np.cos(wake.heading) * bow[1], np.sin(wake.heading) * bow[0], atol=1e-12)  # along it
    s = task.sim.s / task.sim.l
    for top in (0.0, 3.0, -7.5):
        shape = bow + np.array([top, -top, 0.5 * top])[:, None] * s
        _, info = env.reset(seed=5, options={"displacement": shape})
        assert info["mean_square_displacement"] < 1e-20  # zero to rounding
        # held there by the drag, it stays: one period of the wake's lift and the vessel's
        # forcing moves it far less than the bow or the chord it sits in
        _, _, _, _, info = env.step(np.zeros(3, np.float32))
        assert info["mean_square_displacement"] < 1e-3 * np.mean(bow[0] ** 2 + bow[1] ** 2 + top**2)
    vibration = 0.3 * np.sin(2.0 * np.pi * s)  # a bending shape (the second string mode), 0.3 m
    _, info = env.reset(seed=5, options={"displacement": bow + np.array([1.0, 0.0, 0.0])[:, None] * vibration})
    # the trapezoid rule's mean of sin^2 over whole periods is exactly 1/2
    assert info["mean_square_displacement"] == pytest.approx(0.5 * 0.3**2, rel=1e-12)


def test_the_kernel_charges_the_public_vibration_arithmetic():
    """The env's displacement cost is :func:`costs.mean_square` of :func:`costs.vibration` of the
    field with the task's chord and mean shape, to one evaluation's rounding."""
    env, task = _reset()
    rng = np.random.default_rng(0)
    for _ in range(20):
        _, _, _, _, info = env.step(rng.uniform(-0.5, 0.5, 3).astype(np.float32))
    x = task.sim.displacement[None] if task.sim.displacement.ndim == 2 else task.sim.displacement
    weights = costs.TaskArithmetic.of(task.config).node_weights
    expected = costs.mean_square(costs.vibration(x, task._chord, task.mean_shape()), weights)[0]
    assert info["mean_square_displacement"] == pytest.approx(expected, rel=EVALUATION_RTOL)
    assert not np.isclose(expected, costs.mean_square(x, weights)[0], rtol=0.1)  # it is not the v1 cost


def test_a_v1_task_charges_from_rest_to_the_bit():
    """A task charging from rest has a zero chord and mean shape, whatever its scenario."""
    env, task = _reset("RiserVIVHard-v1")
    assert not task._chord.any() and not task.mean_shape().any()
    with pytest.raises(ValueError, match="displacement_reference must be one of"):
        TaskConfig(displacement_reference="mean")
    with pytest.raises(ValueError, match="'mean_shape' needs the viv scenario"):
        TaskConfig(displacement_reference="mean_shape")
