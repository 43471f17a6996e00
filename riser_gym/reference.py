"""Plain-numpy reference implementation of the discretised riser-vessel model.

This is the readable statement of the scheme; :mod:`riser_gym._kernel` is the same
arithmetic in numba, tested against this module. All arrays are batched over envs:
displacements ``x`` and velocities ``v`` are ``(num_envs, 3, N + 1)`` with rows p, q, r
and node 0 at the (pinned) seabed, node N at the vessel.

Discrete Lagrangian (MODEL.md, "Energy"). With ``h = l / N``, element slopes
``a_j = (p_{j+1} - p_j) / h`` (likewise ``b_j`` for q, ``c_j`` for r) and element strain
``e_j = c_j + (a_j^2 + b_j^2) / 2``, nodal curvatures
``kappa_i = (p_{i+1} - 2 p_i + p_{i-1}) / h^2`` for interior nodes (zero at both ends:
the pinned seabed and the moment-free top), the potential energy is

    V = sum_j h [ T/2 (a_j^2 + b_j^2) + EA/2 e_j^2 ] + EI/2 sum_i h (kappa_p,i^2 + kappa_q,i^2)

and the kinetic energy ``1/2 sum_i m_i |v_i|^2`` with lumped masses ``m_i = rho h`` inside,
``rho h / 2 + M`` on the vessel node. Nodal forces are ``-dV/dx``; external loads are the
current's nodal forces ``f(s_i, t) h_i`` plus the vessel disturbance and control force on
the top node; damping is ``c h_i`` per node plus ``d_a`` on the top node.

Time stepping is velocity Verlet, with the damping force taken at the start of the first
half kick and implicitly at the end of the second one (the trapezoidal rule, so the
scheme stays second order and unconditionally stable in the damping):

    v+ = v_n + dt/2 (F_n - C v_n) / m
    x_{n+1} = x_n + dt v+
    v_{n+1} = (v+ + dt/2 F_{n+1} / m) / (1 + dt/2 C / m)
"""

from __future__ import annotations

import numpy as np

from riser_gym import _layout as L

__all__ = ["advance", "conservative_forces", "energy", "external_forces", "lumped"]


def lumped(rows: np.ndarray, n_elements: int, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Lumped nodal masses and damping coefficients, each ``(num_envs, N + 1)``."""
    lengths = L.nodal_lengths(n_elements, h)
    mass = rows[:, L.RHO, None] * lengths
    damping = rows[:, L.DAMP_C, None] * lengths
    mass[:, -1] += rows[:, L.MASS]
    damping[:, -1] += rows[:, L.DAMP_A]
    mass[:, 0] = np.inf  # the pinned node never moves
    return mass, damping


def _element_strains(x: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    slopes = np.diff(x, axis=-1) / h  # (n, 3, N): a, b, c per element
    strain = slopes[:, 2] + 0.5 * (slopes[:, 0] ** 2 + slopes[:, 1] ** 2)
    return slopes, strain


def _curvatures(x: np.ndarray, h: float) -> np.ndarray:
    """Nodal curvatures of p and q, ``(n, 2, N + 1)``, zero at both end nodes."""
    kappa = np.zeros_like(x[:, :2])
    kappa[:, :, 1:-1] = (x[:, :2, 2:] - 2.0 * x[:, :2, 1:-1] + x[:, :2, :-2]) / h**2
    return kappa


def conservative_forces(x: np.ndarray, rows: np.ndarray, h: float) -> np.ndarray:
    """``-dV/dx`` at every node, ``(num_envs, 3, N + 1)``."""
    EI = rows[:, L.EI, None, None]
    EA = rows[:, L.EA, None]
    T = rows[:, L.TENSION, None]
    slopes, strain = _element_strains(x, h)
    element_force = np.empty_like(slopes)  # dV/d(slope) / h ... per element, per axis
    element_force[:, 0] = (T + EA * strain) * slopes[:, 0]
    element_force[:, 1] = (T + EA * strain) * slopes[:, 1]
    element_force[:, 2] = EA * strain
    force = np.zeros_like(x)
    force[:, :, :-1] += element_force
    force[:, :, 1:] -= element_force
    moment = EI * _curvatures(x, h)
    padded = np.pad(moment, ((0, 0), (0, 0), (1, 1)))
    force[:, :2] -= (padded[:, :, :-2] - 2.0 * padded[:, :, 1:-1] + padded[:, :, 2:]) / h
    return force


def vessel_forces(t: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Vessel disturbance ``(d_p, d_q, d_r)`` at per-env times ``t``, ``(num_envs, 3)``."""
    amp = rows[:, L.VESSEL_AMP : L.VESSEL_AMP + 3 * L.K].reshape(-1, 3, L.K)
    freq = rows[:, L.VESSEL_FREQ : L.VESSEL_FREQ + 3 * L.K].reshape(-1, 3, L.K)
    phase = rows[:, L.VESSEL_PHASE : L.VESSEL_PHASE + 3 * L.K].reshape(-1, 3, L.K)
    sines = amp * np.sin(freq * t[:, None, None] + phase)
    return rows[:, L.VESSEL_MEAN : L.VESSEL_MEAN + 3] + sines.sum(axis=-1)


def external_forces(t: np.ndarray, rows: np.ndarray, profile: np.ndarray) -> np.ndarray:
    """Current loads on every node plus the vessel disturbance on the top node."""
    modulation = (1.0 + rows[:, L.LOAD_MOD] * np.sin(rows[:, L.LOAD_MOD_FREQ] * t)) ** 2
    lift = np.sin(rows[:, L.LOAD_SHED_FREQ] * t + rows[:, L.LOAD_PHASE])
    scale = profile * modulation[:, None]
    force = np.zeros((len(t), 3, profile.shape[-1]))
    force[:, 0] = scale * (rows[:, L.LOAD_DRAG_P] + rows[:, L.LOAD_LIFT_P] * lift)[:, None]
    force[:, 1] = scale * (rows[:, L.LOAD_DRAG_Q] + rows[:, L.LOAD_LIFT_Q] * lift)[:, None]
    force[:, :, -1] += vessel_forces(t, rows)
    return force


def total_forces(x, t, rows, profile, h):
    """Conservative plus external nodal forces (no control, no damping)."""
    return conservative_forces(x, rows, h) + external_forces(t, rows, profile)


def advance(
    x: np.ndarray,
    v: np.ndarray,
    force: np.ndarray,
    steps: np.ndarray,
    rows: np.ndarray,
    profile: np.ndarray,
    control: np.ndarray,
    n_steps: int,
    dt: float,
    h: float,
) -> None:
    """Advance every env ``n_steps`` Verlet steps in place.

    ``force`` holds :func:`total_forces` at the current state and is kept up to date;
    ``steps`` counts each env's steps (its time is ``steps * dt``); ``control`` is the
    ``(num_envs, 3)`` force on the vessel, held over the whole advance.
    """
    n_elements = x.shape[-1] - 1
    mass, damping = lumped(rows, n_elements, h)
    mass, damping = mass[:, None, :], damping[:, None, :]
    top_control = np.zeros_like(x)
    top_control[:, :, -1] = control
    implicit = 1.0 + 0.5 * dt * damping / mass
    for _ in range(n_steps):
        v += 0.5 * dt * (force + top_control - damping * v) / mass
        x += dt * v
        steps += 1
        force[:] = total_forces(x, steps * dt, rows, profile, h)
        v[:] = (v + 0.5 * dt * (force + top_control) / mass) / implicit


def energy(x: np.ndarray, v: np.ndarray, rows: np.ndarray, h: float) -> np.ndarray:
    """Discrete total mechanical energy ``E`` [J] of each env (MODEL.md's E)."""
    n_elements = x.shape[-1] - 1
    mass, _ = lumped(rows, n_elements, h)
    mass[:, 0] = 0.0
    kinetic = 0.5 * np.sum(mass * np.sum(v**2, axis=1), axis=-1)
    slopes, strain = _element_strains(x, h)
    stretch = (
        0.5
        * h
        * (
            rows[:, L.TENSION] * np.sum(slopes[:, 0] ** 2 + slopes[:, 1] ** 2, axis=-1)
            + rows[:, L.EA] * np.sum(strain**2, axis=-1)
        )
    )
    bending = 0.5 * h * rows[:, L.EI] * np.sum(_curvatures(x, h) ** 2, axis=(1, 2))
    return kinetic + stretch + bending
