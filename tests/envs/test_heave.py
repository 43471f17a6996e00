"""The heave-driven tension (riser_gym.heave, docs/scenarios/heave.md) against exact and closed-form
facts: no heave is the base model, the Mathieu equation's first-tongue growth rate and no growth
off the tongues, the power balance with the tension's work, and the three backends."""

from __future__ import annotations

import json
import math

import gymnasium as gym
import numpy as np
import pytest

from riser_gym import RiserParams, RiserSimulator, reference
from riser_gym.heave import LEVELS, HeaveTension, TensionerHeave, wave_spectrum
from riser_gym.modes import transverse_frequencies, transverse_mode_shape
from riser_gym.wake import WakeOscillator
from tests.limits import assert_programs_agree

UNDAMPED = RiserParams(c=0.0, d_a=0.0)


def test_no_heave_is_the_base_model_bit_for_bit():
    rng = np.random.default_rng(0)
    base = RiserSimulator(num_envs=2)
    calm = RiserSimulator(num_envs=2)
    flat_sea = HeaveTension(significant_height=(0.0, 0.0)).draw(np.random.default_rng(1))
    assert flat_sea.largest_heave == 0.0
    calm.set_heave([flat_sea, TensionerHeave()])
    for _ in range(50):
        force = rng.uniform(-1, 1, (2, 3)) * 1e6
        base.advance(force, 0.1)
        calm.advance(force, 0.1)
    np.testing.assert_array_equal(calm.displacement, base.displacement)
    np.testing.assert_array_equal(calm.velocity, base.velocity)


# ---------------------------------------------------------------- Mathieu
def _tension_fraction(params: RiserParams, mode: int) -> float:
    """The share of mode ``mode``'s linear stiffness that the tension gives, ``(T / w^2) dw^2/dT``
    (the rest is bending; the vessel adds inertia, not stiffness), from the closed-form frequencies."""
    step = 1e-4
    w = transverse_frequencies(params, mode)[mode - 1]
    up = transverse_frequencies(params.replace(T=params.T * (1 + step)), mode)[mode - 1]
    down = transverse_frequencies(params.replace(T=params.T * (1 - step)), mode)[mode - 1]
    return (up**2 - down**2) / (2 * step) / w**2


def _modal_growth(mode: int, variation: float, ratio: float, duration: float, amplitude: float):
    """Growth rate [1/s] of mode ``mode``'s amplitude ``sqrt(q^2 + (q'/w)^2)`` under
    ``T = T0 (1 + variation cos(ratio w t))``, fitted over the second half of ``duration``, and
    the largest amplitude over the run relative to the first."""
    w = transverse_frequencies(UNDAMPED, mode)[mode - 1]
    sim = RiserSimulator(UNDAMPED, vessel_disturbance="none", distributed_load="none")
    shape = transverse_mode_shape(UNDAMPED, w, sim.s)
    shape /= np.abs(shape).max()
    start = np.zeros((3, sim.n_elements + 1))
    start[0] = amplitude * shape
    start[0, 0] = 0.0
    sim.reset(displacement=start)
    sim.set_heave(TensionerHeave.sinusoidal(UNDAMPED.T, variation, ratio * w))
    mass = reference.lumped(sim._rows, sim.n_elements, sim.h)[0][0]
    mass[0] = 0.0
    norm = np.sum(mass * shape * shape)
    times, amplitudes = [], []
    for _ in range(round(duration / 0.1)):
        sim.advance(np.zeros(3), 0.1)
        q = np.sum(mass * shape * sim.displacement[0, 0]) / norm
        rate = np.sum(mass * shape * sim.velocity[0, 0]) / norm
        times.append(sim.t[0])
        amplitudes.append(math.hypot(q, rate / w))
    times, amplitudes = np.array(times), np.array(amplitudes)
    half = len(times) // 2
    slope = np.polyfit(times[half:], np.log(amplitudes[half:]), 1)[0]
    return w, slope, amplitudes.max() / amplitude


@pytest.mark.parametrize("mode, variation", [(2, 0.1), (3, 0.1), (2, 0.05)])
def test_mode_grows_at_the_first_mathieu_tongue_rate(mode, variation):
    """``q'' + w^2 (1 + f delta cos(2 w t)) q = 0`` (``f`` the tension's share of the modal
    stiffness) grows at ``f delta w / 4`` (the first tongue's rate for small ``f delta``), within 5 %."""
    fraction = _tension_fraction(UNDAMPED, mode)
    assert 0.99 < fraction <= 1.0  # these modes are string modes: bending gives under 1 %
    w, rate, _ = _modal_growth(mode, variation, 2.0, duration=60.0 if mode == 2 else 30.0, amplitude=1e-3)
    expected = fraction * variation * w / 4
    assert rate == pytest.approx(expected, rel=0.05)


@pytest.mark.parametrize("ratio", [1.5, 2.6])
def test_mode_does_not_grow_away_from_the_tongues(ratio):
    """Between the first tongue (2 w) and the second (w), and above the first, the mode stays bounded."""
    _, rate, largest = _modal_growth(2, 0.1, ratio, duration=60.0, amplitude=1e-3)
    assert abs(rate) < 0.005
    assert largest < 1.3


# ---------------------------------------------------------------- energy
def test_constant_offset_tension_conserves_the_energy():
    """A heave frozen at +1 m (frequency 0, phase pi/2) is a constant tension T0 + k_t: without
    damping and forcing the energy with that tension is conserved."""
    heave = TensionerHeave((1.0,), (0.0,), (0.5 * math.pi,), tensioner_stiffness=3e7)
    sim = RiserSimulator(UNDAMPED, vessel_disturbance="none", distributed_load="none")
    sim.set_heave(heave)
    assert sim.tension()[0] == pytest.approx(UNDAMPED.T + 3e7)
    e0 = sim.energy()[0]
    energies = []
    for _ in range(200):
        sim.advance(np.zeros(3), 0.1)
        energies.append(sim.energy()[0])
    assert np.max(np.abs(np.array(energies) - e0)) / e0 < 1e-5


def _power_balance_error(dt: float) -> tuple[float, float, float]:
    """|Delta E - integral of power| over 5 s, the integral of |power|, and the integral of the
    tension's part ``|1/2 dT/dt int p'^2 + q'^2|``."""
    heave = TensionerHeave((2.0, 1.0), (0.9, 1.7), (0.3, 1.1), tensioner_stiffness=2e7, stroke=2.5)
    sim = RiserSimulator(RiserParams(c=50.0), dt=dt, vessel_disturbance="paper", distributed_load="current")
    sim.set_heave(heave)
    force = np.array([-2.0e5, 1.0e5, -5.0e4])

    def tension_power():
        slopes = np.diff(sim.displacement[:, :2], axis=-1) / sim.h
        return 0.5 * sim.h * np.sum(slopes**2) * reference.tension_rate(sim.t, sim._rows)[0]

    e0 = sim.energy()[0]
    p_prev, t_prev = sim.power(force)[0], tension_power()
    work = work_abs = tension_work = 0.0
    for _ in range(round(5.0 / dt)):
        sim.advance(force, dt)
        p_next, t_next = sim.power(force)[0], tension_power()
        work += 0.5 * dt * (p_prev + p_next)
        work_abs += 0.5 * dt * (abs(p_prev) + abs(p_next))
        tension_work += 0.5 * dt * (abs(t_prev) + abs(t_next))
        p_prev, t_prev = p_next, t_next
    return abs(sim.energy()[0] - e0 - work), work_abs, tension_work


def test_power_balance_with_the_tensioners_work_is_second_order():
    """dE/dt (E with the tension of the moment) = the base model's power + 1/2 dT/dt int (p'^2 + q'^2) ds,
    the heave passing the end-stops (stroke 2.5 m, heave up to 3 m)."""
    coarse, scale, tension_work = _power_balance_error(0.01)
    fine, _, _ = _power_balance_error(0.005)
    assert tension_work > 1e3 * coarse  # the tension's term matters: without it the balance fails
    assert coarse / scale < 1e-3
    assert coarse / fine == pytest.approx(4.0, rel=0.35)


# ---------------------------------------------------------------- backends
def _heave_batch(backend: str) -> RiserSimulator:
    sim = RiserSimulator(RiserParams(), num_envs=3, dt=0.005, backend=backend)
    draws = HeaveTension(significant_height=(6.0, 8.0), peak_period=(15.0, 18.0))
    rng = np.random.default_rng(4)
    sim.set_heave([draws.draw(rng), draws.draw(rng), None])
    sim.set_wake([WakeOscillator(speed=1.2, heading=0.5), None, None])
    return sim


@pytest.mark.cross_backend
@pytest.mark.parametrize("backend", ["numpy", "torch"])
def test_backends_agree_with_the_heave_on(backend):
    """With the heaved tension (and a wake in one env) the states part by no more than two
    programs' rounding over 1000 steps (tests/limits.py's ``heave`` and ``viv`` drifts). The
    tension is one evaluation of the heave's sines at the same time, no steps carried: a few ulps
    of each ``sin`` (numba's libm, numpy's SIMD loops, torch's), so 1e-12 (4500 eps) holds it."""
    if backend == "torch":
        pytest.importorskip("torch")
    numba_sim, other = _heave_batch("numba"), _heave_batch(backend)
    rng = np.random.default_rng(1)
    for _ in range(50):
        force = rng.uniform(-1, 1, (3, 3)) * np.array([1e6, 1e6, 2e5])
        numba_sim.advance(force, 0.1)
        other.advance(force, 0.1)
    assert np.ptp(numba_sim.tension()[:2]) > 0
    n_steps = numba_sim.steps_for(5.0)
    for field in ("displacement", "velocity"):
        assert_programs_agree(getattr(other, field), getattr(numba_sim, field), n_steps, field, "heave", "viv")
    np.testing.assert_allclose(other.tension(), numba_sim.tension(), rtol=1e-12)


# ---------------------------------------------------------------- the sea state and the task
def test_drawn_heave_has_the_sea_states_variance_and_band():
    scenario = HeaveTension(significant_height=(4.0, 4.0), peak_period=(10.0, 10.0), n_components=16)
    heave = scenario.draw(np.random.default_rng(0))
    assert 0.5 * sum(a * a for a in heave.amplitudes) == pytest.approx((4.0 / 4) ** 2, rel=1e-12)
    peak = 2 * math.pi / 10.0
    assert min(heave.frequencies) >= 0.7 * peak and max(heave.frequencies) <= 3.0 * peak
    grid = np.linspace(0.01, 20.0, 200001)
    assert np.trapezoid(wave_spectrum(grid, 4.0, 10.0), grid) == pytest.approx(1.0, rel=1e-3)  # Hs^2 / 16
    assert grid[np.argmax(wave_spectrum(grid, 4.0, 10.0))] == pytest.approx(peak, rel=1e-3)
    assert heave.largest_heave <= math.sqrt(2 * 16) * 4.0 / 4


def test_heave_ranges_are_checked():
    with pytest.raises(ValueError, match="heave.significant_height"):
        HeaveTension(significant_height=(1.0, 30.0))
    with pytest.raises(ValueError, match="heave.n_components"):
        HeaveTension(n_components=64)
    with pytest.raises(ValueError, match="TensionerHeave.stroke"):
        TensionerHeave(stroke=0.0)
    with pytest.raises(ValueError, match="unstable"):
        sim = RiserSimulator()  # dt = 0.01 s: stable up to about 1.5 T0
        sim.set_heave(TensionerHeave((10.0,), (0.5,), tensioner_stiffness=3e7, tension_capacity=3.0))


def test_levels_are_json_safe_with_disjoint_sea_states():
    from riser_gym.envs.task import TaskConfig

    for level, splits in LEVELS.items():
        assert json.loads(json.dumps(splits)) == splits
        train, test = (HeaveTension(**splits[s]["heave"]) for s in ("train", "test"))
        TaskConfig(**splits["test"])
        assert train.significant_height[1] <= test.significant_height[0], level
        assert train.peak_period[1] <= test.peak_period[0], level


def test_task_with_both_scenarios_is_seeded_and_draws_after_the_randomisation():
    kwargs = {**LEVELS["hard"]["train"], "viv": {"profile": "stepped", "speed": [1.5, 2.0]}}
    runs = []
    for _ in range(2):
        env = gym.make("RiserVessel3DRandom-v1", **kwargs)
        env.reset(seed=7)
        sim = env.unwrapped.task.sim
        assert sim.heaves[0] is not None and sim.wakes[0] is not None
        assert sim.distributed_loads[0].surface_speed == 0.0  # the wake's current replaces the load
        for _ in range(20):
            env.step(np.zeros(3))
        runs.append((sim.displacement.copy(), sim.wake_variable.copy()))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    np.testing.assert_array_equal(runs[0][1], runs[1][1])
    # the plant drawn is the one the random task without the scenarios draws
    plain = gym.make("RiserVessel3DRandom-v1")
    plain.reset(seed=7)
    assert plain.unwrapped.task.sim.params == env.unwrapped.task.sim.params
