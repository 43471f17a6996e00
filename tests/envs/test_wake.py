"""The wake-oscillator VIV model (riser_gym.wake, docs/scenarios/viv.md) against exact and derived
facts: the van der Pol limit cycle, lock-in of the single cylinder against the linear flutter band
and the harmonic balance, the base model at U = 0, the power balance, the three backends, and the
time step's convergence order."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from riser_gym import RiserParams, RiserSimulator
from riser_gym import _layout as L
from riser_gym.wake import (
    LEVELS,
    WakeCurrent,
    WakeOscillator,
    cylinder_response,
    linear_lock_in_band,
    tuned_amplitude,
)
from tests.limits import assert_programs_agree


# ---------------------------------------------------------------- (a) the uncoupled wake
def test_uncoupled_wake_settles_on_the_van_der_pol_limit_cycle():
    """With no coupling (A = 0) each node's wake is a free van der Pol oscillator: from w = 0.1 it
    grows onto the limit cycle of amplitude 2 (2 + O(eps^2)) and angular frequency Omega (1 - eps^2 / 16
    + O(eps^4))."""
    wake = WakeOscillator(speed=1.0, coupling=0.0)
    sim = RiserSimulator(num_envs=1, dt=0.005, vessel_disturbance="none", distributed_load="none")
    sim.set_wake(wake)
    sim.reset(wake=0.1)
    omega = float(wake.wake_frequency(1.0))
    node = 50
    samples = []
    for _ in range(round(120.0 / 0.005 / 4)):
        sim._advance_steps(np.zeros((1, 3)), 4)
        samples.append(sim.wake_variable[0, node])
    w = np.array(samples[len(samples) // 2 :])  # the last 60 s, on the cycle
    assert np.max(np.abs(w)) == pytest.approx(2.0, rel=0.01)
    up = np.flatnonzero((w[:-1] < 0) & (w[1:] >= 0))
    crossings = up + w[up] / (w[up] - w[up + 1])
    frequency = 2 * math.pi / (np.mean(np.diff(crossings)) * 4 * 0.005)
    assert frequency == pytest.approx(omega * (1 - 0.3**2 / 16), rel=0.002)
    # the wake grew from 0.1: the test is not reading its initial value
    assert samples[0] < 0.5


# ---------------------------------------------------------------- (b) lock-in of the single cylinder
MASS_NUMBER = 10.0  # mu = (m_s + m_f) / (rho_w D^2)


def test_cylinder_frequency_locks_on_the_structure_inside_the_linear_flutter_band():
    """The response frequency follows the structure's (within 3 %) over a band of U_r around
    1 / St = 5 and the Strouhal frequency (within 10 %) outside it. The band sits inside de Langre's
    (2006) linear coupled-mode flutter band (4.04, 6.57) at mu = 10 and covers most of it."""
    low, high = linear_lock_in_band(MASS_NUMBER)
    assert (low, high) == pytest.approx((4.036, 6.568), abs=1e-3)
    velocities = np.arange(3.0, 9.01, 0.25)
    responses = [cylinder_response(u, MASS_NUMBER) for u in velocities]
    locked = np.array([abs(f - 1.0) < 0.03 for _, f in responses])
    band = velocities[locked]
    assert locked.any()
    assert np.all(np.diff(np.flatnonzero(locked)) == 1)  # one band
    assert low <= band.min() and band.max() <= high
    assert (band.max() - band.min()) / (high - low) > 0.5
    assert 1 / 0.2 >= band.min() and 1 / 0.2 <= band.max()
    for u, (_, f) in zip(velocities, responses, strict=True):
        if u < low - 0.5 or u > high + 0.5:
            assert f / (0.2 * u) == pytest.approx(1.0, abs=0.1), u  # the Strouhal frequency
    amplitudes = np.array([a for a, _ in responses])
    assert amplitudes[locked].min() > 2 * amplitudes[~locked].max()  # lock-in is where it vibrates


@pytest.mark.parametrize("damping_ratio", [0.0, 0.005])
def test_cylinder_amplitude_at_tuning_matches_the_harmonic_balance(damping_ratio):
    """At U_r = 1 / St (wake and structure tuned) the amplitude is the harmonic balance's
    y0 / D = (2 M / lam) sqrt(1 + A M / (eps lam)) (0.218 without structural damping), within 3 %."""
    expected = tuned_amplitude(MASS_NUMBER, damping_ratio)
    amplitude, frequency = cylinder_response(5.0, MASS_NUMBER, damping_ratio)
    assert amplitude == pytest.approx(expected, rel=0.03)
    assert frequency == pytest.approx(1.0, abs=0.02)


# ---------------------------------------------------------------- (c) U = 0 and the power balance
def test_wake_at_zero_current_is_the_base_model_bit_for_bit():
    rng = np.random.default_rng(0)
    base = RiserSimulator(num_envs=3)
    still = RiserSimulator(num_envs=3)
    still.set_wake([WakeOscillator(speed=0.0), WakeOscillator(speed=0.0, profile="stepped", heading=1.0), None])
    for _ in range(50):
        force = rng.uniform(-1, 1, (3, 3)) * 1e6
        base.advance(force, 0.1)
        still.advance(force, 0.1)
    np.testing.assert_array_equal(still.displacement, base.displacement)
    np.testing.assert_array_equal(still.velocity, base.velocity)
    assert np.all(still.wake_variable == 0.1)  # still water: the wake is frozen


def _power_balance_error(dt: float, wake: WakeOscillator) -> tuple[float, float]:
    sim = RiserSimulator(RiserParams(c=50.0), dt=dt, vessel_disturbance="paper", distributed_load="current")
    sim.set_wake(wake)
    force = np.array([-2.0e5, 1.0e5, -5.0e4])
    e0 = sim.energy()[0]
    p_prev = sim.power(force)[0]
    work = work_abs = 0.0
    for _ in range(round(5.0 / dt)):
        sim.advance(force, dt)
        p_next = sim.power(force)[0]
        work += 0.5 * dt * (p_prev + p_next)
        work_abs += 0.5 * dt * (abs(p_prev) + abs(p_next))
        p_prev = p_next
    return abs(sim.energy()[0] - e0 - work), work_abs


@pytest.mark.parametrize("speed", [0.0, 1.2], ids=["still", "current"])
def test_power_balance_with_the_wake_is_second_order(speed):
    """dE/dt = power of the loads (the wake's lift and drag included) and the control minus the
    damping (the fluid-added damping included); without current it is the base model's balance."""
    wake = WakeOscillator(speed=speed, heading=0.7)
    coarse, scale = _power_balance_error(0.01, wake)
    fine, _ = _power_balance_error(0.005, wake)
    assert coarse / scale < 1e-3
    assert coarse / fine == pytest.approx(4.0, rel=0.35)


# ---------------------------------------------------------------- (d) the three backends
def _wake_batch(backend: str) -> RiserSimulator:
    sim = RiserSimulator(num_envs=4, backend=backend)
    sim.set_wake(
        [
            WakeOscillator(speed=1.0, heading=0.3),
            WakeOscillator(profile="sheared", speed=1.6, heading=-2.0),
            WakeOscillator(profile="stepped", speed=2.0, step_fraction=0.5, heading=2.5),
            None,
        ]
    )
    sim.reset(wake=np.random.default_rng(5).uniform(-0.1, 0.1, (4, sim.n_elements + 1)))
    return sim


@pytest.mark.cross_backend
@pytest.mark.parametrize("backend", ["numpy", "torch"])
def test_backends_agree_with_the_wake_on(backend):
    """With the wakes grown, the riser's and the wake's states part by no more than two programs'
    rounding over 500 steps (tests/limits.py's ``viv`` drift, each wake row to its own scale)."""
    if backend == "torch":
        pytest.importorskip("torch")
    numba_sim = _wake_batch("numba")
    other = _wake_batch(backend)
    rng = np.random.default_rng(1)
    for _ in range(50):  # 5 s, a new force each period
        force = rng.uniform(-1, 1, (4, 3)) * np.array([1e6, 1e6, 2e5])
        numba_sim.advance(force, 0.1)
        other.advance(force, 0.1)
    assert np.abs(numba_sim.wake_variable[:3]).max() > 1.0  # the wakes grew
    n_steps = numba_sim.steps_for(5.0)
    for field in ("displacement", "velocity", "wake_variable", "wake_rate"):
        assert_programs_agree(getattr(other, field), getattr(numba_sim, field), n_steps, field, "viv")


def test_copied_simulator_keeps_the_wake():
    sim = _wake_batch("numba")
    sim.advance(np.zeros(3), 1.0)
    twin = copy.deepcopy(sim)
    sim.advance(np.zeros(3), 1.0)
    twin.advance(np.zeros(3), 1.0)
    np.testing.assert_array_equal(sim.wake_variable, twin.wake_variable)


def test_simulator_pickled_before_the_models_loads_with_them_off():
    import pickle

    sim = RiserSimulator(num_envs=2)
    sim.advance(np.zeros(3), 1.0)
    twin = copy.deepcopy(sim)
    old = sim.__dict__.copy()  # what a pickle of the simulator before the models held
    for name in ("_wake", "_wake_coef", "_wake_model", "_heave_model"):
        del old[name]
    old["_rows"] = old["_rows"][:, : L.WAKE]
    restored = RiserSimulator.__new__(RiserSimulator)
    restored.__setstate__(pickle.loads(pickle.dumps(old)))
    restored.advance(np.zeros(3), 1.0)
    twin.advance(np.zeros(3), 1.0)
    np.testing.assert_array_equal(restored.displacement, twin.displacement)
    assert restored.wakes == (None, None) and restored.heaves == (None, None)


# ---------------------------------------------------------------- (e) convergence in dt
def _sampled(dt: float) -> np.ndarray:
    sim = RiserSimulator(RiserParams(), n_elements=50, dt=dt, vessel_disturbance="none", distributed_load="none")
    sim.set_wake(WakeOscillator(speed=1.0, heading=0.4))
    sim.reset(wake=0.5 * np.sin(np.linspace(0, 3 * math.pi, 51)))
    out = []
    for _ in range(8):
        sim.advance(np.zeros(3), 0.5)
        out.append(np.concatenate([sim.displacement[0, :2, ::2].ravel(), 0.01 * sim.wake_variable[0, ::2]]))
    return np.array(out)


def test_second_order_convergence_in_time_with_the_wake():
    solutions = [_sampled(dt) for dt in (0.01, 0.005, 0.0025, 0.00125)]
    differences = [float(np.sqrt(np.mean((a - b) ** 2))) for a, b in zip(solutions[:-1], solutions[1:], strict=True)]
    orders = [math.log2(differences[k] / differences[k + 1]) for k in range(2)]
    assert min(orders) > 1.8, (differences, orders)
    assert max(orders) < 2.5, (differences, orders)


# ---------------------------------------------------------------- inputs
def test_wake_ranges_are_checked():
    with pytest.raises(ValueError, match="viv.speed"):
        WakeCurrent(speed=(0.5, 9.0))
    with pytest.raises(ValueError, match="low <= high"):
        WakeCurrent(speed=(1.0, 0.5))
    with pytest.raises(ValueError, match="profile"):
        WakeCurrent(profile="tidal")
    with pytest.raises(ValueError, match="WakeOscillator.diameter"):
        WakeOscillator(diameter=0.0)
    with pytest.raises(ValueError, match="WakeOscillator"):
        RiserSimulator().set_wake("uniform")


def test_stepped_profile_is_still_above_the_step():
    wake = WakeOscillator(profile="stepped", speed=1.0, step_fraction=0.45)
    sim = RiserSimulator(num_envs=1)
    sim.set_wake(wake)
    coef = sim._wake_coef[0]
    in_current = sim.s <= 0.45 * sim.l
    assert np.all(coef[L.WAKE_LIFT, 1:][in_current[1:]] > 0)
    assert np.all(coef[L.WAKE_LIFT][~in_current] == 0)
    assert np.all(coef[L.WAKE_COUPLING][~in_current] == 0)


def test_levels_are_json_safe_task_kwargs_with_disjoint_splits():
    import json

    from riser_gym.envs.task import TaskConfig

    for level, splits in LEVELS.items():
        assert json.loads(json.dumps(splits)) == splits
        train, test = (WakeCurrent(**splits[s]["viv"]) for s in ("train", "test"))
        TaskConfig(**splits["train"])
        disjoint_speed = train.speed[1] <= test.speed[0] or test.speed[1] <= train.speed[0]
        assert disjoint_speed or train.profile != test.profile, level


def test_reset_sets_the_wake_rate_and_refuses_non_finite_wake_state():
    sim = RiserSimulator(n_elements=20, num_envs=2, vessel_disturbance="none", distributed_load="none")
    sim.set_wake(WakeOscillator(speed=1.0))
    rate = np.linspace(-1.0, 1.0, 21)
    sim.reset(wake=0.2, wake_rate=rate)
    np.testing.assert_array_equal(sim.wake_rate, np.tile(rate, (2, 1)))
    sim.reset(wake=0.2)
    assert np.all(sim.wake_rate == 0.0)  # the default: the env's draw starts at rest
    with pytest.raises(ValueError, match="wake_rate must be finite"):
        sim.reset(wake_rate=np.full(21, np.nan))
    with pytest.raises(ValueError, match="wake must be finite"):
        sim.reset(wake=np.inf)
