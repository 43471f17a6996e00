"""Physics checks of the simulator against exact facts (MODEL.md), and its input handling."""

from __future__ import annotations

import math

import numpy as np
import pytest

from riser_gym import (
    CurrentLoad,
    RiserParams,
    RiserSimulator,
    SineSeries,
    VesselDisturbance,
    reference,
    stable_dt,
)
from riser_gym.modes import axial_frequencies, axial_mode_shape, transverse_frequencies, transverse_mode_shape
from tests.limits import assert_programs_agree

UNDAMPED = RiserParams(c=0.0, d_a=0.0)


def smooth_initial_shape(params: RiserParams, s: np.ndarray, amplitude: float = 1.0) -> np.ndarray:
    """A smooth, boundary-compatible shape: mixtures of the first two linear modes per axis."""
    wt = transverse_frequencies(params, 2)
    wa = axial_frequencies(params, 2)
    p = transverse_mode_shape(params, wt[0], s) + 0.3 * transverse_mode_shape(params, wt[1], s)
    q = 0.5 * transverse_mode_shape(params, wt[0], s) - 0.2 * transverse_mode_shape(params, wt[1], s)
    r = 0.1 * axial_mode_shape(params, wa[0], s) + 0.05 * axial_mode_shape(params, wa[1], s)
    return amplitude * np.stack([p, q, r])


# ---------------------------------------------------------------- energy and power
def test_energy_is_conserved_without_damping_or_forcing():
    sim = RiserSimulator(UNDAMPED, vessel_disturbance="none", distributed_load="none")
    e0 = sim.energy()[0]
    energies = []
    for _ in range(200):  # 20 s from the paper's initial condition
        sim.advance(np.zeros(3), 0.1)
        energies.append(sim.energy()[0])
    energies = np.array(energies)
    assert e0 > 1e7  # the initial condition stores real energy (T p'^2 ...), the test is not vacuous
    assert np.max(np.abs(energies - e0)) / e0 < 1e-5
    # and it moved: the vessel swings, the energy is exchanged between kinetic and potential
    assert np.max(np.abs(sim.displacement[0, 0] - sim.paper_initial_displacement()[0])) > 1.0


def _power_balance_error(dt: float) -> tuple[float, float]:
    """|Delta E - integral of power| and the integral of |power| over 5 s, forcing and damping on."""
    sim = RiserSimulator(RiserParams(c=50.0), dt=dt, vessel_disturbance="paper", distributed_load="current")
    force = np.array([-2.0e5, 1.0e5, -5.0e4])
    e0 = sim.energy()[0]
    p_prev = sim.power(force)[0]
    work = 0.0
    work_abs = 0.0
    for _ in range(round(5.0 / dt)):
        sim.advance(force, dt)
        p_next = sim.power(force)[0]
        work += 0.5 * dt * (p_prev + p_next)
        work_abs += 0.5 * dt * (abs(p_prev) + abs(p_next))
        p_prev = p_next
    return abs(sim.energy()[0] - e0 - work), work_abs


def test_power_balance_with_forcing_and_damping_is_second_order():
    coarse, scale = _power_balance_error(0.01)
    fine, _ = _power_balance_error(0.005)
    assert coarse / scale < 1e-3
    assert coarse / fine == pytest.approx(4.0, rel=0.35)  # second order in dt


# ---------------------------------------------------------------- convergence
def _sampled_solution(n_elements: int, dt: float, duration: float = 4.0, samples: int = 8) -> np.ndarray:
    """The field at 26 common nodes and the top slopes, sampled over ``duration``, on a smooth
    case: a boundary-compatible mixture of linear modes, 10 m at the top, damping on, no
    forcing (a load switched on at t = 0 would start a non-smooth wave)."""
    params = RiserParams()
    sim = RiserSimulator(params, n_elements=n_elements, dt=dt, vessel_disturbance="none", distributed_load="none")
    sim.reset(displacement=smooth_initial_shape(params, sim.s, amplitude=10.0))
    stride = n_elements // 25
    out = []
    for _ in range(samples):
        sim.advance(np.zeros(3), duration / samples)
        out.append(np.concatenate([sim.displacement[0, :, ::stride].ravel(), 1e3 * sim.top_slope[0]]))
    return np.array(out)


def _rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a - b) ** 2)))


def test_second_order_convergence_in_space():
    dt = 0.0025  # one dt, stable on every grid, so only h changes
    solutions = [_sampled_solution(n, dt) for n in (25, 50, 100, 200)]
    # successive differences shrink by 4 per halving of h for a second-order scheme
    differences = [_rms(a, b) for a, b in zip(solutions[:-1], solutions[1:], strict=True)]
    orders = [math.log2(differences[k] / differences[k + 1]) for k in range(2)]
    assert min(orders) > 1.8, (differences, orders)
    assert max(orders) < 2.5, (differences, orders)


def test_second_order_convergence_in_time():
    solutions = [_sampled_solution(50, dt) for dt in (0.01, 0.005, 0.0025, 0.00125)]
    differences = [_rms(a, b) for a, b in zip(solutions[:-1], solutions[1:], strict=True)]
    orders = [math.log2(differences[k] / differences[k + 1]) for k in range(2)]
    assert min(orders) > 1.8, (differences, orders)
    assert max(orders) < 2.5, (differences, orders)


# ---------------------------------------------------------------- natural frequencies
def _linear_stiffness(sim: RiserSimulator, axis: int) -> np.ndarray:
    """Exact linear stiffness of ``axis`` about rest from the scheme's own forces (central
    differences cancel the quadratic terms of the nonlinear forces)."""
    n = sim.n_elements
    eps = 1e-6
    stiffness = np.zeros((n, n))
    for k in range(1, n + 1):
        x = np.zeros((1, 3, n + 1))
        x[0, axis, k] = eps
        plus = reference.conservative_forces(x, sim._rows[:1], sim.h)
        minus = reference.conservative_forces(-x, sim._rows[:1], sim.h)
        stiffness[:, k - 1] = -(plus - minus)[0, axis, 1:] / (2 * eps)
    return stiffness


def _discrete_frequencies(sim: RiserSimulator, axis: int) -> np.ndarray:
    mass = reference.lumped(sim._rows[:1], sim.n_elements, sim.h)[0][0, 1:]
    scaled = _linear_stiffness(sim, axis) / np.sqrt(np.outer(mass, mass))
    return np.sqrt(np.sort(np.linalg.eigvalsh(0.5 * (scaled + scaled.T))))


def test_closed_form_characteristic_roots_are_roots():
    import scipy.optimize as scipy_optimize  # a dev dependency: the independent root finder

    from riser_gym.modes import transverse_characteristic

    params = RiserParams()
    for w in transverse_frequencies(params, 5):
        root = scipy_optimize.brentq(lambda x: transverse_characteristic(params, x), w * 0.999, w * 1.001)
        assert root == pytest.approx(w, rel=1e-10)
    # the first mode is the vessel swinging on the tensioned riser: close to a pendulum of
    # stiffness T / l and mass M + rho l / 3
    params = RiserParams()
    swing = math.sqrt((params.T / params.l) / (params.M + params.rho * params.l / 3))
    assert transverse_frequencies(params, 1)[0] == pytest.approx(swing, rel=0.02)


@pytest.mark.parametrize("params", [RiserParams(), RiserParams(M=1.0e6, T=1.0e8, EI=4.0e7)])
def test_linear_frequencies_match_closed_form(params):
    sim = RiserSimulator(params)
    transverse = _discrete_frequencies(sim, 0)[:5]
    axial = _discrete_frequencies(sim, 2)[:2]
    np.testing.assert_allclose(transverse, transverse_frequencies(params, 5), rtol=5e-3)
    np.testing.assert_allclose(axial, axial_frequencies(params, 2), rtol=5e-3)
    np.testing.assert_allclose(_discrete_frequencies(sim, 1)[:5], transverse, rtol=1e-12)


def test_first_mode_period_in_time_domain():
    """A small first-mode shape oscillates at the closed-form frequency in the simulation."""
    params = UNDAMPED
    sim = RiserSimulator(params, vessel_disturbance="none", distributed_load="none")
    omega = transverse_frequencies(params, 1)[0]
    shape = np.zeros((3, sim.n_elements + 1))
    shape[0] = 0.01 * transverse_mode_shape(params, omega, sim.s)
    sim.reset(displacement=shape)
    tops = []
    for _ in range(1000):
        sim.advance(np.zeros(3), 0.1)
        tops.append(sim.top_displacement[0, 0])
    tops = np.array(tops)
    t = 0.1 * np.arange(1, 1001)
    crossings = t[:-1] - tops[:-1] * 0.1 / (tops[1:] - tops[:-1])
    crossings = crossings[np.sign(tops[:-1]) != np.sign(tops[1:])]
    measured = math.pi / np.mean(np.diff(crossings))
    assert measured == pytest.approx(omega, rel=5e-3)


# ---------------------------------------------------------------- symmetry, batching, backends
def test_swapping_p_and_q_swaps_the_solution():
    params = RiserParams()
    vessel = VesselDisturbance(
        p=SineSeries(1e5, (2e4, 1e4), (0.7, 0.5)),
        q=SineSeries(-5e4, (3e4,), (0.9,), (0.4,)),
        r=SineSeries(3e4, (2e3,), (0.5,)),
    )
    load = CurrentLoad(surface_speed=1.3, heading=0.3, lift_phase=0.2)
    mirrored_vessel = VesselDisturbance(p=vessel.q, q=vessel.p, r=vessel.r)
    mirrored_load = CurrentLoad(surface_speed=1.3, heading=math.pi / 2 - 0.3, lift_phase=0.2 + math.pi)
    sim = RiserSimulator(
        params, num_envs=2, vessel_disturbance=[vessel, mirrored_vessel], distributed_load=[load, mirrored_load]
    )
    shape = smooth_initial_shape(params, sim.s, amplitude=5.0)
    sim.reset(displacement=np.stack([shape, shape[[1, 0, 2]]]))
    force = np.array([[2e5, -1e5, 3e4], [-1e5, 2e5, 3e4]])
    for _ in range(50):
        sim.advance(force, 0.1)
    x = sim.displacement
    assert np.max(np.abs(x[0] - x[0, [1, 0, 2]])) > 0.1  # p and q really differ
    np.testing.assert_allclose(x[1], x[0, [1, 0, 2]], rtol=0, atol=1e-9)


def _mixed_batch_setup(num_envs: int):
    rng = np.random.default_rng(3)
    params = [RiserParams(M=9.6e6 * rng.uniform(0.7, 1.3), T=3e8 * rng.uniform(0.8, 1.2)) for _ in range(num_envs)]
    loads = [CurrentLoad(surface_speed=rng.uniform(0, 2), heading=rng.uniform(-3, 3)) for _ in range(num_envs)]
    vessels = ["paper" if k % 2 else "none" for k in range(num_envs)]
    forces = rng.normal(0, 2e5, size=(num_envs, 3))
    return params, loads, vessels, forces


@pytest.mark.cross_backend
@pytest.mark.parametrize("num_envs", [3, 9])  # 9 runs the multi-threaded kernel
def test_batch_equals_envs_run_one_by_one(num_envs):
    """Bit for bit, the multi-threaded kernel too: it is another compiled function but the same
    arithmetic in the same order (each env's loop is the one cached ``_advance_env``, compiled
    without fast-math, so LLVM may neither reorder nor fuse into FMAs), on any CPU."""
    params, loads, vessels, forces = _mixed_batch_setup(num_envs)
    batch = RiserSimulator(params, num_envs=num_envs, vessel_disturbance=vessels, distributed_load=loads)
    singles = [
        RiserSimulator(params[k], vessel_disturbance=vessels[k], distributed_load=loads[k]) for k in range(num_envs)
    ]
    for _ in range(20):
        batch.advance(forces, 0.1)
        for k, sim in enumerate(singles):
            sim.advance(forces[k], 0.1)
    for k, sim in enumerate(singles):
        np.testing.assert_array_equal(batch.displacement[k], sim.displacement[0])
        np.testing.assert_array_equal(batch.velocity[k], sim.velocity[0])
        assert batch.t[k] == sim.t[0]


@pytest.mark.cross_backend
def test_numba_kernel_matches_numpy_reference():
    """The kernel's and the reference's states part by no more than two programs' rounding over
    500 steps (random plants and currents: tests/limits.py's ``random`` drift)."""
    params, loads, vessels, forces = _mixed_batch_setup(4)
    kwargs = dict(num_envs=4, vessel_disturbance=vessels, distributed_load=loads)
    fast = RiserSimulator(params, backend="numba", **kwargs)
    slow = RiserSimulator(params, backend="numpy", **kwargs)
    for _ in range(10):
        fast.advance(forces, 0.5)
        slow.advance(forces, 0.5)
    n_steps = fast.steps_for(5.0)
    assert_programs_agree(fast.displacement, slow.displacement, n_steps, "displacement", "random")
    assert_programs_agree(fast.velocity, slow.velocity, n_steps, "velocity", "random")
    np.testing.assert_array_equal(fast.t, slow.t)


def test_partial_reset_and_per_env_time():
    sim = RiserSimulator(num_envs=3)
    sim.advance(np.zeros(3), 1.0)
    moved = sim.displacement.copy()
    sim.reset(env_ids=np.array([False, True, False]))
    np.testing.assert_allclose(sim.t, [1.0, 0.0, 1.0])
    np.testing.assert_array_equal(sim.displacement[1], sim.paper_initial_displacement())
    np.testing.assert_array_equal(sim.displacement[[0, 2]], moved[[0, 2]])
    sim.advance(np.zeros(3), 0.5)
    single = RiserSimulator()
    single.advance(np.zeros(3), 0.5)
    np.testing.assert_array_equal(sim.displacement[1], single.displacement[0])


def test_disturbances_evaluated_in_kernel_match_their_definitions():
    load = CurrentLoad(surface_speed=1.5, heading=0.7)
    vessel = VesselDisturbance.paper()
    sim = RiserSimulator(vessel_disturbance=vessel, distributed_load=load)
    sim.advance(np.zeros(3), 3.7)
    t = sim.t[0]
    nodal = sim.external_forces()[0]
    expected = load(sim.s, t, sim.l) * np.where(sim.s == 0, 0.0, np.where(sim.s == sim.l, sim.h / 2, sim.h))
    expected[:, -1] += vessel(t)
    np.testing.assert_allclose(nodal, expected, rtol=1e-12, atol=1e-9)
    assert np.all(np.abs(vessel(np.linspace(0, 100, 1001))) <= vessel.bound[:, None] + 1e-9)


# ---------------------------------------------------------------- bad input, blow-up
@pytest.mark.parametrize("field", ["l", "EI", "EA", "T", "rho", "M"])
@pytest.mark.parametrize("value", [0.0, -1.0, math.nan])
def test_non_positive_parameters_are_refused(field, value):
    with pytest.raises(ValueError, match=f"RiserParams.{field}"):
        RiserParams(**{field: value})


@pytest.mark.parametrize("field", ["c", "d_a"])
def test_negative_damping_is_refused(field):
    with pytest.raises(ValueError, match=f"RiserParams.{field}"):
        RiserParams(**{field: -1.0})


def test_bad_simulator_arguments_are_refused():
    with pytest.raises(ValueError, match="vessel_disturbance"):
        RiserSimulator(vessel_disturbance="tsunami")
    with pytest.raises(ValueError, match="distributed_load"):
        RiserSimulator(distributed_load="wind")
    with pytest.raises(ValueError, match="n_elements"):
        RiserSimulator(n_elements=2)
    with pytest.raises(ValueError, match="num_envs"):
        RiserSimulator(num_envs=0)
    bound = stable_dt(RiserParams(), 100)
    with pytest.raises(ValueError, match=r"stability bound") as info:
        RiserSimulator(dt=1.01 * bound)
    assert f"{bound:.6g}" in str(info.value)
    with pytest.raises(ValueError, match="dt"):
        RiserSimulator(dt=-0.001)
    sim = RiserSimulator(num_envs=2)
    with pytest.raises(ValueError, match="params"):
        sim.set_params(RiserParams(T=3e10))  # too stiff for the current dt
    with pytest.raises(ValueError, match="CurrentLoad.diameter"):
        CurrentLoad(diameter=-0.5)


def test_bad_state_and_force_are_refused():
    sim = RiserSimulator(num_envs=2)
    with pytest.raises(ValueError, match="force must have shape"):
        sim.advance(np.zeros(4), 0.1)
    with pytest.raises(ValueError, match="force must be finite"):
        sim.advance(np.array([0.0, math.nan, 0.0]), 0.1)
    with pytest.raises(ValueError, match="duration"):
        sim.advance(np.zeros(3), 0.015)
    with pytest.raises(ValueError, match="displacement must have shape"):
        sim.reset(displacement=np.zeros((3, 50)))
    bad = sim.paper_initial_displacement()
    bad[0, 0] = 1.0
    with pytest.raises(ValueError, match="pinned"):
        sim.reset(displacement=bad)
    with pytest.raises(ValueError, match="env_ids"):
        sim.reset(env_ids=[5])


def test_non_finite_state_is_flagged_and_frozen():
    sim = RiserSimulator(num_envs=2)
    force = np.array([[1e308, 0.0, 0.0], [0.0, 0.0, 0.0]])
    for _ in range(3):
        sim.advance(force, 0.1)
    assert sim.finite.tolist() == [False, True]
    frozen_t = sim.t[0]
    sim.advance(np.zeros(3), 0.1)
    assert sim.t[0] == frozen_t and sim.t[1] == pytest.approx(0.4)
    reference_sim = RiserSimulator()
    reference_sim.advance(np.zeros(3), 0.4)
    np.testing.assert_array_equal(sim.displacement[1], reference_sim.displacement[0])
    sim.reset(env_ids=[0])
    assert sim.finite.all()


def test_a_dt_at_the_stability_bound_is_refused_and_the_margin_runs():
    bound = stable_dt(RiserParams(), 100)
    with pytest.raises(ValueError, match=r"0.95 x the stability bound"):
        RiserSimulator(dt=bound)  # marginal: the paper's case blows up at t = 6.4 s
    sim = RiserSimulator(dt=0.95 * bound)
    n = round(0.1 / sim.dt)
    for _ in range(1000):  # 100+ s of the paper's case, uncontrolled
        sim._advance_steps(np.zeros((1, 3)), n)
    assert sim.finite.all() and np.abs(sim.displacement).max() < 10.0


def test_every_env_of_a_batch_must_share_the_grid_length():
    with pytest.raises(ValueError, match=r"params\[1\].l = 500.0 must equal params\[0\].l"):
        RiserSimulator([RiserParams(), RiserParams(l=500.0)], num_envs=2)


@pytest.mark.parametrize("changes", [{"T": 1e308}, {"rho": 1e-300}, {"EA": 1e300}])
def test_plants_without_a_usable_time_step_are_refused_not_hung(changes):
    with pytest.raises(ValueError, match="stability bound"):
        RiserSimulator(RiserParams(**changes))
    with pytest.raises(ValueError, match="stability bound"):
        RiserSimulator().set_params(RiserParams(**changes))


def test_a_duration_shorter_than_one_step_is_refused():
    sim = RiserSimulator()
    with pytest.raises(ValueError, match="whole multiple of dt"):
        sim.advance(np.zeros(3), 1e-12)  # used to run zero steps, time staying at 0
    assert sim.steps_for(0.0) == 0 and sim.steps_for(0.1) == 10
