"""LQG on the linearised coupled wake-structure model (``lqg_wake``): its linear model against
closed forms and the nonlinear simulator, its frame, and its errors."""

from __future__ import annotations

import dataclasses
import math

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv

import riser_gym  # noqa: F401  (registers the ids)
from baselines.aware import LQGVIVController
from baselines.lqg import LQGController
from baselines.registry import BASELINES, baseline_class
from baselines.tune_lqg import episode_scores
from baselines.wake_lqg import LQGWakeController, current_heading_reader, design_current
from riser_gym.linear import linearize, linearize_wake_axis
from riser_gym.params import RiserParams
from riser_gym.simulator import RiserSimulator
from riser_gym.wake import WakeCurrent, WakeOscillator

SMALL = 20  # elements: the linearisations in well under a second
STEPPED = WakeOscillator(profile="stepped", speed=1.2, step_fraction=0.5)


@pytest.fixture(scope="module")
def model():
    return linearize_wake_axis(STEPPED, n_elements=SMALL)


def test_the_wake_state_is_the_nodes_in_current(model):
    s = np.linspace(0.0, RiserParams().l, SMALL + 1)
    np.testing.assert_array_equal(model.nodes, np.flatnonzero((s > 0) & (s <= 0.5 * RiserParams().l)))
    assert model.A.shape == (2 * (SMALL + len(model.nodes)),) * 2
    assert model.n_structure == SMALL


def test_without_coupling_and_lift_the_wake_is_verlets_harmonic_oscillator():
    """With ``A = 0`` and ``C_L0 = 0`` each wake is ``w'' + Omega^2 w = 0`` stepped by velocity
    Verlet: over one period its eigenvalues are ``exp(+-i k theta)``, ``cos theta = 1 - (Omega
    h)^2 / 2`` per step ``h``, ``k`` steps; the riser's block is the base model's plus the
    fluid-added damping, which only damps it."""
    free = dataclasses.replace(STEPPED, coupling=0.0, lift_coefficient=0.0)
    wake = linearize_wake_axis(free, n_elements=SMALL)
    n, m = SMALL, len(wake.nodes)
    idx = np.concatenate([np.arange(n, n + m), np.arange(2 * n + m, 2 * (n + m))])
    block = wake.A[np.ix_(idx, idx)]
    sim = RiserSimulator(n_elements=SMALL, num_envs=1)
    steps = sim.steps_for(0.1)
    omega = free.wake_frequency(free.speed)
    angle = steps * math.acos(1.0 - 0.5 * (omega * sim.dt) ** 2)
    eig = np.linalg.eigvals(block)
    np.testing.assert_allclose(np.abs(eig), 1.0, atol=1e-9)
    np.testing.assert_allclose(np.sort(np.abs(np.angle(eig))), np.full(2 * m, angle), rtol=1e-9)
    riser = np.concatenate([np.arange(n), np.arange(n + m, 2 * n + m)])
    base = linearize(n_elements=SMALL)[1].A
    assert np.abs(np.linalg.eigvals(wake.A[np.ix_(riser, riser)])).max() < np.abs(np.linalg.eigvals(base)).max()
    np.testing.assert_allclose(wake.A[np.ix_(riser, idx)], 0.0, atol=1e-12)  # no lift


def test_linear_model_reproduces_the_nonlinear_simulator_at_small_amplitude(model):
    """From a small random state (wake with the van der Pol term off) under random forces, the
    simulator and the linear model agree over 10 periods to well within the perturbation's size."""
    rng = np.random.default_rng(0)
    n, m = SMALL, len(model.nodes)
    sim = RiserSimulator(n_elements=n, num_envs=1, vessel_disturbance="none", distributed_load="none", backend="numpy")
    sim.set_wake(dataclasses.replace(STEPPED, van_der_pol=1e-12))
    state = 1e-3 * rng.standard_normal(2 * (n + m))
    x, v = np.zeros((3, n + 1)), np.zeros((3, n + 1))
    w, r = np.zeros(n + 1), np.zeros(n + 1)
    x[1, 1:], w[model.nodes], v[1, 1:], r[model.nodes] = np.split(state, [n, n + m, 2 * n + m])
    sim.reset(displacement=x, velocity=v, wake=w, wake_rate=r)
    for _ in range(10):
        force = 1e4 * rng.standard_normal()
        sim.advance(np.array([0.0, force, 0.0]), 0.1)
        state = model.A @ state + model.b * force
        nonlinear = np.concatenate(
            [sim.displacement[0, 1, 1:], sim.wake_variable[0, model.nodes], sim.velocity[0, 1, 1:],
             sim.wake_rate[0, model.nodes]]
        )  # fmt: skip
        np.testing.assert_allclose(nonlinear, state, atol=1e-3 * np.abs(state).max())


def test_the_coupled_model_flutters_and_both_designs_stabilise_it():
    """At the VIV hard training split's middle current, the coupled linear model has growing
    modes near the wake frequency (coupled-mode flutter, de Langre 2006); the LQR on the coupled
    model stabilises them, and each design's loop and filter are stable."""
    viv = gym.make("RiserVIVHard-v1").unwrapped.config.viv
    full = linearize_wake_axis(design_current(viv), n_elements=SMALL)
    eig = np.linalg.eigvals(full.A)
    growing = eig[np.abs(eig) > 1.0 + 1e-6]
    assert len(growing) > 0
    omega = design_current(viv).wake_frequency(design_current(viv).speed)
    assert np.min(np.abs(np.abs(np.angle(growing)) / 0.1 - omega)) < 0.3 * omega
    for coupled in (False, True):
        controller = LQGWakeController(viv=viv, coupled_lqr=coupled, n_elements=SMALL)
        cross = controller.axes[1]
        assert cross.n_x == full.A.shape[0]
        assert cross.estimator_radius < 1.0
        if coupled:
            F = cross.F[: cross.n_x + 1, : cross.n_x + 1]
            closed = F - np.outer(cross.G[: cross.n_x + 1], cross.K[: cross.n_x + 1])
            assert np.abs(np.linalg.eigvals(closed)).max() < 1.0


def test_without_the_current_the_design_is_exactly_lqg():
    env = gym.make("RiserVessel3DRandom-v1", n_elements=SMALL)
    controller = LQGWakeController.from_env(env)
    assert controller.viv is None
    plain = LQGController.from_env(env)
    obs, _ = env.reset(seed=3)
    for _ in range(40):
        a, b = controller.predict(obs)[0], plain.predict(obs)[0]
        np.testing.assert_array_equal(a, b)
        obs, *_ = env.step(a)


def test_heading_reader_reads_each_envs_drawn_heading():
    env = gym.make("RiserVIVEasy-v1")
    env.reset(seed=5)
    heading = env.unwrapped.task.sim.wakes[0].heading
    assert current_heading_reader(env)() == pytest.approx([heading])
    vec = DummyVecEnv([lambda: gym.make("RiserVIVEasy-v1"), lambda: gym.make("RiserVIVEasy-v1")])
    vec.seed(7)
    vec.reset()
    expected = [e.unwrapped.task.sim.wakes[0].heading for e in vec.envs]
    assert len(set(expected)) == 2
    np.testing.assert_allclose(current_heading_reader(vec)(), expected)
    assert np.all(current_heading_reader(gym.make("RiserVessel3DRandom-v1"))() == 0.0)


def test_the_frame_follows_the_heading_on_the_hard_level():
    """On VIV hard training seeds the design is within 1 % of ``lqg_viv`` (the lift is worth
    little there; docs/baselines.md), and told a heading a quarter turn off it is far worse: the
    turn into the current's frame is what makes it work."""
    seeds, grid = [0, 1], {"n_elements": 30}
    viv = episode_scores(LQGVIVController.from_env, "RiserVIVHard-v1", seeds, **grid)
    wake = episode_scores(LQGWakeController.from_env, "RiserVIVHard-v1", seeds, **grid)

    def wrong(venv):
        reader = current_heading_reader(venv)
        return LQGWakeController.from_env(venv, heading=lambda: reader() + 0.5 * math.pi)

    off = episode_scores(wrong, "RiserVIVHard-v1", seeds, **grid)
    assert np.all(np.abs(wake / viv - 1.0) < 0.01)
    assert np.all(off > 1.05 * wake)


def test_registry_and_errors():
    assert baseline_class("lqg_wake") is LQGWakeController
    assert BASELINES["lqg_wake"].scenario == "viv" and BASELINES["lqg_wake"].test_model
    viv = WakeCurrent()
    with pytest.raises(ValueError, match="heading must be a function"):
        LQGWakeController(viv=viv, heading=0.3, n_elements=SMALL)
    with pytest.raises(ValueError, match="wake_noise"):
        LQGWakeController(viv=viv, wake_noise=-1.0, n_elements=SMALL)
    obs = np.zeros((2, 12))
    with pytest.raises(ValueError, match=r"heading\(\) must return shape \(2,\)"):
        LQGWakeController(viv=viv, heading=lambda: np.zeros(3), n_elements=SMALL).predict(obs)
    with pytest.raises(ValueError, match="finite headings"):
        LQGWakeController(viv=viv, heading=lambda: np.full(2, np.nan), n_elements=SMALL).predict(obs)


def test_the_estimate_is_turned_back_to_p_and_q():
    """The filter works in the current's frame; its readable estimate is on p, q, r: the top
    displacement it estimates follows the simulator's on each axis."""
    env = gym.make("RiserVIVEasy-v1", n_elements=30)
    controller = LQGWakeController.from_env(env)
    obs, _ = env.reset(seed=2)
    assert abs(math.sin(env.unwrapped.task.sim.wakes[0].heading)) > 0.2  # a heading that mixes p and q
    for _ in range(100):
        obs, *_ = env.step(controller.predict(obs)[0])
    true = env.unwrapped.task.sim.displacement[0, :, -1]
    estimate = controller.estimate[0, :, 29]  # the top node (the state leaves the pinned node out)
    assert controller.estimate.shape == (1, 3, 60)
    np.testing.assert_allclose(estimate[:2], true[:2], atol=0.05 * np.abs(true[:2]).max() + 1e-3)
