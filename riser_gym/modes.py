"""Closed-form linear natural frequencies and mode shapes of the riser-vessel system.

Transverse (p or q), linearised about rest: ``EI X'''' - T X'' - rho w^2 X = 0`` with the
pinned bottom ``X(0) = X''(0) = 0``, the moment-free top ``X''(l) = 0`` and the vessel
``-M w^2 X(l) = -T X'(l) + EI X'''(l)``. With ``alpha^2`` and ``-beta^2`` the roots of
``EI k^2 - T k - rho w^2 = 0`` the bottom conditions leave
``X = A sinh(alpha s) + C sin(beta s)``. Writing ``A' = A cosh(alpha l)`` (``alpha l`` is
about 4000 with the paper's values, so the hyperbolic terms must be scaled) and using
``T + EI beta^2 = EI alpha^2``, ``EI alpha^2 - T = EI beta^2``, the two top conditions have
a non-trivial solution when

    f(w) = alpha^2 tanh(alpha l) [M w^2 sin(beta l) - EI alpha^2 beta cos(beta l)]
         + beta^2 sin(beta l) [M w^2 tanh(alpha l) + EI alpha beta^2] = 0,

with the shape ``X(s) = C [beta^2 sin(beta l) / (alpha^2 tanh(alpha l)) sinh(alpha s) /
cosh(alpha l) + sin(beta s)]``.

Axial (r): ``rho r_tt = EA r''``, ``r(0) = 0``, ``M r_tt(l) = -EA r'(l)``. With
``r = sin(gamma s)``, ``w = gamma sqrt(EA / rho)``, the vessel condition is
``M gamma sin(gamma l) - rho cos(gamma l) = 0`` (i.e. ``gamma l tan(gamma l) = rho l / M``).
"""

from __future__ import annotations

import math

import numpy as np

from riser_gym.params import RiserParams

__all__ = [
    "axial_frequencies",
    "axial_mode_shape",
    "transverse_characteristic",
    "transverse_frequencies",
    "transverse_mode_shape",
]


def _wavenumbers(params: RiserParams, omega: float) -> tuple[float, float]:
    root = math.sqrt(params.T**2 + 4.0 * params.EI * params.rho * omega**2)
    alpha2 = (params.T + root) / (2.0 * params.EI)
    beta2 = 2.0 * params.rho * omega**2 / (params.T + root)  # = (root - T) / (2 EI), no cancellation
    return math.sqrt(alpha2), math.sqrt(beta2)


def transverse_characteristic(params: RiserParams, omega: float) -> float:
    """The scaled characteristic function ``f(w)`` whose roots are the transverse frequencies."""
    alpha, beta = _wavenumbers(params, omega)
    l, EI, M = params.l, params.EI, params.M  # noqa: E741  (the paper's riser length l)
    th = math.tanh(alpha * l)
    sb, cb = math.sin(beta * l), math.cos(beta * l)
    w2 = omega**2
    return alpha**2 * th * (M * w2 * sb - EI * alpha**2 * beta * cb) + beta**2 * sb * (
        M * w2 * th + EI * alpha * beta**2
    )


def _roots(func, n: int, step: float, start: float) -> np.ndarray:
    """First ``n`` sign changes of ``func`` on a grid of ``step`` from ``start``, refined by bisection."""
    roots: list[float] = []
    a, fa = start, func(start)
    while len(roots) < n:
        b = a + step
        fb = func(b)
        if fa == 0.0:
            roots.append(a)
        elif fa * fb < 0.0:
            lo, hi, flo = a, b, fa
            for _ in range(200):
                mid = 0.5 * (lo + hi)
                fm = func(mid)
                if fm == 0.0 or hi - lo < 1e-15 * hi:
                    break
                if flo * fm < 0.0:
                    hi = mid
                else:
                    lo, flo = mid, fm
            roots.append(0.5 * (lo + hi))
        a, fa = b, fb
    return np.array(roots)


def transverse_frequencies(params: RiserParams, n: int) -> np.ndarray:
    """The first ``n`` transverse natural angular frequencies [rad/s]."""
    # roots are spaced about pi sqrt(T / rho) / l apart; scan at a small fraction of that
    spacing = math.pi * params.transverse_wave_speed / params.l
    return _roots(lambda w: transverse_characteristic(params, w), n, spacing / 50.0, spacing / 1e4)


def transverse_mode_shape(params: RiserParams, omega: float, s: np.ndarray) -> np.ndarray:
    """The transverse mode shape at frequency ``omega``, normalised to ``max |X| = 1``."""
    s = np.asarray(s, dtype=float)
    alpha, beta = _wavenumbers(params, omega)
    l = params.l  # noqa: E741  (the paper's riser length l)
    ratio = beta**2 * math.sin(beta * l) / (alpha**2 * math.tanh(alpha * l))
    # sinh(alpha s) / cosh(alpha l), without overflow
    hyper = (np.exp(alpha * (s - l)) - np.exp(-alpha * (s + l))) / (1.0 + math.exp(-2.0 * alpha * l))
    shape = ratio * hyper + np.sin(beta * s)
    return shape / np.max(np.abs(shape))


def axial_frequencies(params: RiserParams, n: int) -> np.ndarray:
    """The first ``n`` axial natural angular frequencies [rad/s]."""
    l = params.l  # noqa: E741  (the paper's riser length l)

    def vessel_condition(gamma_l: float) -> float:
        return params.M * gamma_l * math.sin(gamma_l) - params.rho * l * math.cos(gamma_l)

    gamma_l = _roots(vessel_condition, n, math.pi / 200.0, 1e-9)
    return gamma_l / l * params.axial_wave_speed


def axial_mode_shape(params: RiserParams, omega: float, s: np.ndarray) -> np.ndarray:
    """The axial mode shape ``sin(gamma s)`` at frequency ``omega``, normalised to ``max |r| = 1``."""
    gamma = omega / params.axial_wave_speed
    shape = np.sin(gamma * np.asarray(s, dtype=float))
    return shape / np.max(np.abs(shape))
