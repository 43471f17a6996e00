"""The numba kernel: :mod:`riser_gym.reference`'s scheme, fused into one pass per step.

Same arithmetic as the numpy reference (tests check they agree to rounding). The batch
loop is a ``prange``: compiled once serially (small batches, no thread start-up cost) and
once in parallel (large batches).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from riser_gym import _layout as L

_K = L.K
_EI, _EA, _T, _RHO, _C, _DA, _M = L.EI, L.EA, L.TENSION, L.RHO, L.DAMP_C, L.DAMP_A, L.MASS
_VMEAN, _VCOUNT, _VAMP, _VFREQ, _VPHASE = (
    L.VESSEL_MEAN,
    L.VESSEL_COUNT,
    L.VESSEL_AMP,
    L.VESSEL_FREQ,
    L.VESSEL_PHASE,
)
_DRAG_P, _DRAG_Q, _LIFT_P, _LIFT_Q = L.LOAD_DRAG_P, L.LOAD_DRAG_Q, L.LOAD_LIFT_P, L.LOAD_LIFT_Q
_MOD, _MOD_FREQ, _SHED_FREQ, _PHASE = L.LOAD_MOD, L.LOAD_MOD_FREQ, L.LOAD_SHED_FREQ, L.LOAD_PHASE


@nb.njit(cache=True, fastmath=False, inline="always")
def _forces(x, force, row, profile, t, h, moment_p, moment_q):
    """Conservative plus external forces of one env into ``force`` (3, N + 1)."""
    n = x.shape[1] - 1
    EI, EA, T = row[_EI], row[_EA], row[_T]
    inv_h = 1.0 / h
    inv_h2 = inv_h * inv_h
    for i in range(n + 1):
        force[0, i] = 0.0
        force[1, i] = 0.0
        force[2, i] = 0.0
    moment_p[0] = 0.0
    moment_q[0] = 0.0
    moment_p[n] = 0.0
    moment_q[n] = 0.0
    for j in range(n):
        a = (x[0, j + 1] - x[0, j]) * inv_h
        b = (x[1, j + 1] - x[1, j]) * inv_h
        c = (x[2, j + 1] - x[2, j]) * inv_h
        strain = c + 0.5 * (a * a + b * b)
        axial = EA * strain
        tension = T + axial
        fa = tension * a
        fb = tension * b
        force[0, j] += fa
        force[1, j] += fb
        force[2, j] += axial
        force[0, j + 1] -= fa
        force[1, j + 1] -= fb
        force[2, j + 1] -= axial
    for i in range(1, n):
        moment_p[i] = EI * (x[0, i + 1] - 2.0 * x[0, i] + x[0, i - 1]) * inv_h2
        moment_q[i] = EI * (x[1, i + 1] - 2.0 * x[1, i] + x[1, i - 1]) * inv_h2
    for k in range(1, n + 1):
        left_p = moment_p[k - 1]
        left_q = moment_q[k - 1]
        right_p = moment_p[k + 1] if k < n else 0.0
        right_q = moment_q[k + 1] if k < n else 0.0
        force[0, k] -= (left_p - 2.0 * moment_p[k] + right_p) * inv_h
        force[1, k] -= (left_q - 2.0 * moment_q[k] + right_q) * inv_h
    # current load: profile(s) * (1 + eps sin(w_m t))^2 * (drag + lift sin(w_v t + phase))
    modulation = 1.0 + row[_MOD] * math.sin(row[_MOD_FREQ] * t)
    modulation *= modulation
    lift = math.sin(row[_SHED_FREQ] * t + row[_PHASE])
    coef_p = modulation * (row[_DRAG_P] + row[_LIFT_P] * lift)
    coef_q = modulation * (row[_DRAG_Q] + row[_LIFT_Q] * lift)
    if coef_p != 0.0 or coef_q != 0.0:
        for i in range(1, n + 1):
            force[0, i] += coef_p * profile[i]
            force[1, i] += coef_q * profile[i]
    for axis in range(3):
        d = row[_VMEAN + axis]
        for k in range(int(row[_VCOUNT + axis])):
            off = axis * _K + k
            d += row[_VAMP + off] * math.sin(row[_VFREQ + off] * t + row[_VPHASE + off])
        force[axis, n] += d


def _advance_batch(x, v, force, steps, finite, rows, profile, control, n_steps, dt, h, refresh):
    """Advance each finite env ``n_steps`` steps (or, with ``refresh``, only recompute its
    force cache for the envs where ``finite`` is true)."""
    num_envs, _, n_nodes = x.shape
    n = n_nodes - 1
    for e in nb.prange(num_envs):
        if not finite[e]:
            continue
        row = rows[e]
        xe, ve, fe, prof = x[e], v[e], force[e], profile[e]
        moment_p = np.empty(n + 1)
        moment_q = np.empty(n + 1)
        if refresh:
            _forces(xe, fe, row, prof, steps[e] * dt, h, moment_p, moment_q)
            continue
        rho, c = row[_RHO], row[_C]
        inv_m = 1.0 / (rho * h)
        damp = c * h
        inv_m_top = 1.0 / (0.5 * rho * h + row[_M])
        damp_top = 0.5 * c * h + row[_DA]
        half = 0.5 * dt
        implicit = 1.0 / (1.0 + half * damp * inv_m)
        implicit_top = 1.0 / (1.0 + half * damp_top * inv_m_top)
        up, uq, ur = control[e, 0], control[e, 1], control[e, 2]
        step = steps[e]  # a local counter: writing steps[e] every step false-shares cache lines
        for _ in range(n_steps):
            for axis in range(3):
                for i in range(1, n):
                    ve[axis, i] += half * (fe[axis, i] - damp * ve[axis, i]) * inv_m
                    xe[axis, i] += dt * ve[axis, i]
            ve[0, n] += half * (fe[0, n] + up - damp_top * ve[0, n]) * inv_m_top
            ve[1, n] += half * (fe[1, n] + uq - damp_top * ve[1, n]) * inv_m_top
            ve[2, n] += half * (fe[2, n] + ur - damp_top * ve[2, n]) * inv_m_top
            xe[0, n] += dt * ve[0, n]
            xe[1, n] += dt * ve[1, n]
            xe[2, n] += dt * ve[2, n]
            step += 1
            _forces(xe, fe, row, prof, step * dt, h, moment_p, moment_q)
            for axis in range(3):
                for i in range(1, n):
                    ve[axis, i] = (ve[axis, i] + half * fe[axis, i] * inv_m) * implicit
            ve[0, n] = (ve[0, n] + half * (fe[0, n] + up) * inv_m_top) * implicit_top
            ve[1, n] = (ve[1, n] + half * (fe[1, n] + uq) * inv_m_top) * implicit_top
            ve[2, n] = (ve[2, n] + half * (fe[2, n] + ur) * inv_m_top) * implicit_top
        steps[e] = step
        total = 0.0
        for axis in range(3):
            for i in range(n_nodes):
                total += xe[axis, i] + ve[axis, i]
        finite[e] = math.isfinite(total)


advance_serial = nb.njit(cache=True)(_advance_batch)
advance_parallel = nb.njit(cache=False, parallel=True)(_advance_batch)
