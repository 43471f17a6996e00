"""Packed per-env parameter rows shared by the numba kernel and the numpy reference.

Each env of a batch owns one float64 row of length ``ROW_SIZE``: the plant parameters,
the vessel disturbance's sine series and the current load's coefficients. Passing one
array instead of twenty keeps the kernel's call overhead low (one riser advancing 0.1 s
is a few microseconds of arithmetic).
"""

from __future__ import annotations

import math

import numpy as np

from riser_gym.disturbances import MAX_SINE_TERMS, CurrentLoad, VesselDisturbance
from riser_gym.params import RiserParams

K = MAX_SINE_TERMS
EI, EA, TENSION, RHO, DAMP_C, DAMP_A, MASS = range(7)
VESSEL_MEAN = 7  # 3 entries: p, q, r
VESSEL_COUNT = 10  # 3 entries: number of sine terms per axis (stored as float)
VESSEL_AMP = 13  # 3 * K entries, axis-major
VESSEL_FREQ = VESSEL_AMP + 3 * K
VESSEL_PHASE = VESSEL_FREQ + 3 * K
LOAD = VESSEL_PHASE + 3 * K
# load coefficients: C_D cos(th), C_D sin(th), -C_L sin(th), C_L cos(th), eps, w_m, w_v, phase
LOAD_DRAG_P, LOAD_DRAG_Q, LOAD_LIFT_P, LOAD_LIFT_Q = LOAD, LOAD + 1, LOAD + 2, LOAD + 3
LOAD_MOD, LOAD_MOD_FREQ, LOAD_SHED_FREQ, LOAD_PHASE = LOAD + 4, LOAD + 5, LOAD + 6, LOAD + 7
ROW_SIZE = LOAD + 8


def pack_row(params: RiserParams, vessel: VesselDisturbance, load: CurrentLoad, row: np.ndarray) -> None:
    """Write one env's parameters and disturbance coefficients into ``row``."""
    row[:] = 0.0
    row[[EI, EA, TENSION, RHO, DAMP_C, DAMP_A, MASS]] = (
        params.EI,
        params.EA,
        params.T,
        params.rho,
        params.c,
        params.d_a,
        params.M,
    )
    for axis, series in enumerate(vessel.axes):
        n = len(series.amplitudes)
        row[VESSEL_MEAN + axis] = series.mean
        row[VESSEL_COUNT + axis] = n
        row[VESSEL_AMP + axis * K : VESSEL_AMP + axis * K + n] = series.amplitudes
        row[VESSEL_FREQ + axis * K : VESSEL_FREQ + axis * K + n] = series.frequencies
        row[VESSEL_PHASE + axis * K : VESSEL_PHASE + axis * K + n] = series.phases
    cos_h, sin_h = math.cos(load.heading), math.sin(load.heading)
    row[LOAD_DRAG_P] = load.drag_coefficient * cos_h
    row[LOAD_DRAG_Q] = load.drag_coefficient * sin_h
    row[LOAD_LIFT_P] = -load.lift_coefficient * sin_h
    row[LOAD_LIFT_Q] = load.lift_coefficient * cos_h
    row[LOAD_MOD] = load.modulation
    row[LOAD_MOD_FREQ] = load.modulation_frequency
    row[LOAD_SHED_FREQ] = load.shedding_frequency
    row[LOAD_PHASE] = load.lift_phase


def nodal_lengths(n_elements: int, h: float) -> np.ndarray:
    """Length of riser lumped on each node: 0 on the pinned seabed node, h/2 at the top."""
    weights = np.full(n_elements + 1, h)
    weights[0] = 0.0
    weights[-1] = 0.5 * h
    return weights


def load_profile(load: CurrentLoad, s: np.ndarray, l: float, h: float) -> np.ndarray:  # noqa: E741  (the paper's riser length l)
    """Nodal force per unit force coefficient, ``1/2 rho_w D U(s)^2`` times the nodal length."""
    return load.dynamic_pressure_profile(s, l) * nodal_lengths(len(s) - 1, h)
