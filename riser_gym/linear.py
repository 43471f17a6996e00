"""The discrete scheme linearised at rest over one control period: ``x+ = A x + B u + G f``.

At rest the riser's linear dynamics split into three independent axes: the transverse ones,
``p`` and ``q``, are alike, and the axial one, ``r``, couples to them only through the
second-order strain ``(p'^2 + q'^2) / 2``. Each axis has the state ``[x_1 .. x_N, v_1 .. v_N]``
(node displacements and velocities, the pinned node 0 left out; ``2 N`` entries) and, over
one control period, the exact linear map of the project's own velocity-Verlet scheme:

    state+ = A state + b u + g f

with ``u`` the force on the vessel [N] held over the period (the control or the vessel
disturbance) and ``f`` a multiplier of a static distributed load (the ``current`` load's drag
profile at its nominal speed, along that axis), also held. The matrices are central
differences of :class:`riser_gym.RiserSimulator` itself around rest, batched in one call, so
they are the simulator's scheme and not a second discretisation of the PDE; at rest the scheme
is linear up to terms of second order in the perturbation, which the central differences
cancel. ``tests/baselines/test_lqg.py`` checks the model against the nonlinear simulator.

The full finite-difference state is kept (no modal reduction): with 100 elements an axis has
200 states, small enough for the Riccati and Kalman equations (a few seconds), and nothing is
lost that a reduction would have to justify.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from riser_gym import _layout as L
from riser_gym.disturbances import CurrentLoad
from riser_gym.params import RiserParams
from riser_gym.simulator import RiserSimulator

__all__ = ["AXES", "AxisModel", "WakeAxisModel", "field_of", "linearize", "linearize_wake_axis", "state_of"]

AXES = ("p", "q", "r")
#: Perturbation sizes of the central differences: displacement [m], velocity [m/s], force [N].
EPS_STATE = 1e-3
EPS_FORCE = 1e3


@dataclass(frozen=True)
class AxisModel:
    """The linear model of one axis over one control period.

    Attributes:
        axis: ``"p"``, ``"q"`` or ``"r"``.
        A: ``(2N, 2N)`` state transition.
        b: ``(2N,)`` response to a force [N] on the vessel held over the period.
        g: ``(2N,)`` response to the static load profile ``load_profile`` held over the period.
        load_profile: ``(N,)`` nodal forces [N] of one unit of ``f`` (nodes 1..N).
        C: ``(2, 2N)``: the sampled top displacement and the top slope (the env's second-order
            one-sided difference) from the state.
        weights: ``(N,)`` trapezoid weights of ``(1/l) int (.)^2 ds`` on the nodes 1..N.
        h: element length [m]; control_dt: the period [s].
    """

    axis: str
    A: np.ndarray
    b: np.ndarray
    g: np.ndarray
    load_profile: np.ndarray
    C: np.ndarray
    weights: np.ndarray
    h: float
    control_dt: float

    @property
    def n_nodes(self) -> int:
        return self.A.shape[0] // 2


def state_of(displacement: np.ndarray, velocity: np.ndarray, axis: int) -> np.ndarray:
    """The ``(..., 2N)`` state of one axis from ``(..., 3, N + 1)`` fields."""
    return np.concatenate([displacement[..., axis, 1:], velocity[..., axis, 1:]], axis=-1)


def field_of(state: np.ndarray) -> np.ndarray:
    """The ``(..., N + 1)`` displacement of one axis (node 0 pinned) from its state."""
    n = state.shape[-1] // 2
    return np.concatenate([np.zeros((*state.shape[:-1], 1)), state[..., :n]], axis=-1)


def top_samples_and_weights(n: int, h: float, size: int) -> tuple[np.ndarray, np.ndarray]:
    """``C`` ``(2, size)``: the sampled top displacement and top slope (the env's second-order
    one-sided difference) from a state whose first ``n`` entries are the displacements of the
    nodes 1..N; ``weights`` ``(N,)``: the trapezoid weights of ``(1/l) int (.)^2 ds`` on them."""
    weights = np.full(n, 1.0 / n)
    weights[-1] *= 0.5
    slope = np.zeros((2, size))
    slope[0, n - 1] = 1.0
    slope[1, [n - 1, n - 2, n - 3]] = np.array([3.0, -4.0, 1.0]) / (2.0 * h)
    return slope, weights


#: The headings of :func:`static_load_columns`' four envs: +p, -p, +q, -q.
HEADINGS = (0.0, np.pi, 0.5 * np.pi, -0.5 * np.pi)


def static_load_columns(sim: RiserSimulator, control_dt: float) -> tuple[np.ndarray, np.ndarray]:
    """The ``p`` and ``q`` axes' load columns ``g`` ``(2N,)``: the one-period response of ``sim``
    (four envs, reset at rest, under a static load at the :data:`HEADINGS`) with no control,
    central in the heading (``(+p - -p) / 2``, ``(+q - -q) / 2``). Advances ``sim``."""
    sim.advance(np.zeros(3), control_dt)
    after = np.stack([state_of(sim.displacement, sim.velocity, a) for a in range(3)], axis=1)
    return (after[0, 0] - after[1, 0]) / 2.0, (after[2, 1] - after[3, 1]) / 2.0


def linearize(
    params: RiserParams | None = None, n_elements: int = 100, control_dt: float = 0.1
) -> tuple[AxisModel, ...]:
    """The three axes' linear models of the scheme at rest (no loads) over ``control_dt``.

    Raises ``ValueError`` (from the simulator) for a bad plant, grid or period.
    """
    params = RiserParams() if params is None else params
    n = n_elements
    size = 2 * n  # per axis
    # envs: +-eps on each of the 3 * 2N state entries, +-force on each axis
    n_state = 3 * size
    num = 2 * n_state + 6
    # the numpy reference (tested equal to the kernel) needs no compilation of the parallel kernel
    sim = RiserSimulator(
        params, n_elements=n, num_envs=num, vessel_disturbance="none", distributed_load="none", backend="numpy"
    )
    sim.steps_for(control_dt)  # a whole multiple of the simulator's step, or a ValueError
    x0 = np.zeros((num, 3, n + 1))
    v0 = np.zeros((num, 3, n + 1))
    force = np.zeros((num, 3))
    for j in range(n_state):
        axis, k = divmod(j, size)
        for sign, e in ((1.0, 2 * j), (-1.0, 2 * j + 1)):
            if k < n:
                x0[e, axis, k + 1] = sign * EPS_STATE
            else:
                v0[e, axis, k - n + 1] = sign * EPS_STATE
    for axis in range(3):
        force[2 * n_state + 2 * axis, axis] = EPS_FORCE
        force[2 * n_state + 2 * axis + 1, axis] = -EPS_FORCE
    sim.reset(displacement=x0, velocity=v0)
    sim.advance(force, control_dt)
    after = np.stack([state_of(sim.displacement, sim.velocity, a) for a in range(3)], axis=1)  # (num, 3, 2N)
    plus, minus = after[0 : 2 * n_state : 2], after[1 : 2 * n_state : 2]
    jacobian = (plus - minus) / (2 * EPS_STATE)  # (3 * 2N inputs, 3 outputs, 2N)
    forces = (after[2 * n_state :: 2] - after[2 * n_state + 1 :: 2]) / (2 * EPS_FORCE)  # (3 inputs, 3, 2N)

    # the current's drag alone, constant in time
    base = CurrentLoad()
    steady = {"modulation": 0.0, "lift_coefficient": 0.0}
    loads = [dataclasses.replace(base, **steady, heading=h) for h in HEADINGS]
    load_sim = RiserSimulator(params, n_elements=n, num_envs=4, vessel_disturbance="none", distributed_load=loads)
    load_sim.reset(displacement=np.zeros((3, n + 1)))
    load_columns = static_load_columns(load_sim, control_dt)
    profile = L.load_profile(base, sim.s, sim.l, sim.h)[1:] * base.drag_coefficient

    slope, weights = top_samples_and_weights(n, sim.h, size)
    models = []
    for axis in range(3):
        A = jacobian[axis * size : (axis + 1) * size, axis].T
        g = load_columns[axis] if axis < 2 else np.zeros(size)
        models.append(
            AxisModel(
                axis=AXES[axis],
                A=A,
                b=forces[axis, axis].copy(),
                g=g,
                load_profile=profile.copy(),
                C=slope,
                weights=weights,
                h=sim.h,
                control_dt=float(control_dt),
            )
        )
    return tuple(models)


@dataclass(frozen=True)
class WakeAxisModel(AxisModel):
    """The cross-flow axis coupled with its wake oscillators, linear over one control period.

    The state is ``[y_1 .. y_N, w_1 .. w_M, y'_1 .. y'_N, w'_1 .. w'_M]``: the ``q`` axis's node
    displacements, the wake variables of the ``M`` nodes in current (:attr:`nodes`), then their
    rates, so that the first half are "displacements" as in :class:`AxisModel`; ``g`` is zero
    (the cross-flow axis has no static load), ``C`` and ``weights`` are zero on the wake.
    """

    nodes: np.ndarray  # (M,) the node indices (1..N) of the wake states

    @property
    def n_structure(self) -> int:
        """``N``, the riser's nodes in the state."""
        return self.n_nodes - len(self.nodes)

    @property
    def riser_entries(self) -> np.ndarray:
        """``(2N,)``: where the riser's ``[y, y']`` (an :class:`AxisModel` state) sit in the state."""
        n, m = self.n_structure, len(self.nodes)
        return np.concatenate([np.arange(n), np.arange(n + m, 2 * n + m)])

    @property
    def wake_entries(self) -> np.ndarray:
        """``(2M,)``: where the wake's ``[w, w']`` sit in the state."""
        n, m = self.n_structure, len(self.nodes)
        return np.concatenate([np.arange(n, n + m), np.arange(2 * n + m, 2 * (n + m))])


def linearize_wake_axis(wake, params: RiserParams | None = None, n_elements: int = 100, control_dt: float = 0.1):
    """The cross-flow axis and its wake, :class:`WakeAxisModel`, linearised at rest (``w = 0``)
    with the wake's van der Pol damping replaced by its average over the limit cycle, zero.

    ``wake`` (a :class:`riser_gym.wake.WakeOscillator`) is turned to heading 0, so that the
    cross-flow axis is ``q`` and the in-line one ``p``; ``van_der_pol`` is set to 1e-12. The
    result is the scheme's own map (central differences of the numpy reference, as
    :func:`linearize`): the lift ``C_L0 w``, the acceleration coupling and the fluid-added
    damping included, the in-line mean drag cancelled by the differences."""
    params = RiserParams() if params is None else params
    n = n_elements
    design = dataclasses.replace(wake, heading=0.0, van_der_pol=1e-12)
    sim = RiserSimulator(
        params, n_elements=n, num_envs=1, vessel_disturbance="none", distributed_load="none", backend="numpy"
    )
    nodes = np.flatnonzero(L.wake_coefficients(design, sim.s, sim.l, sim.h)[L.WAKE_COUPLING] > 0.0)
    m = len(nodes)
    size = 2 * (n + m)
    num = 2 * size + 2
    sim = RiserSimulator(
        params, n_elements=n, num_envs=num, vessel_disturbance="none", distributed_load="none", backend="numpy"
    )
    sim.set_wake(design)
    x0 = np.zeros((num, 3, n + 1))
    v0 = np.zeros((num, 3, n + 1))
    w0 = np.zeros((num, n + 1))
    r0 = np.zeros((num, n + 1))
    targets = (  # the state's blocks: (array, its nodes)
        (x0[:, 1], np.arange(1, n + 1)),
        (w0, nodes),
        (v0[:, 1], np.arange(1, n + 1)),
        (r0, nodes),
    )
    j = 0
    for array, where in targets:
        for node in where:
            array[2 * j, node] = EPS_STATE
            array[2 * j + 1, node] = -EPS_STATE
            j += 1
    force = np.zeros((num, 3))
    force[2 * size, 1] = EPS_FORCE
    force[2 * size + 1, 1] = -EPS_FORCE
    sim.reset(displacement=x0, velocity=v0, wake=w0, wake_rate=r0)
    sim.advance(force, control_dt)
    after = np.concatenate(
        [sim.displacement[:, 1, 1:], sim.wake_variable[:, nodes], sim.velocity[:, 1, 1:], sim.wake_rate[:, nodes]],
        axis=1,
    )
    A = ((after[0 : 2 * size : 2] - after[1 : 2 * size : 2]) / (2 * EPS_STATE)).T
    b = (after[2 * size] - after[2 * size + 1]) / (2 * EPS_FORCE)
    C, weights = top_samples_and_weights(n, sim.h, size)  # the riser's displacements come first
    return WakeAxisModel(
        axis="q",
        A=A,
        b=b,
        g=np.zeros(size),
        load_profile=np.zeros(n),  # no static load on the cross-flow axis
        C=C,
        weights=np.concatenate([weights, np.zeros(m)]),
        h=sim.h,
        control_dt=float(control_dt),
        nodes=nodes,
    )
