"""Heave-driven top tension: the parametric (Mathieu) excitation of the riser's modes
(docs/scenarios/heave.md).

The hull heaves with the waves, ``eta(t) = R sum_k a_k sin(w_k t + phi_k)``, the components drawn
from a wave spectrum (JONSWAP, Pierson-Moskowitz as its ``gamma = 1`` case) of significant height
``Hs`` and peak period ``Tp`` with random phases; ``R`` is the hull's heave response (1: the hull
follows the sea surface, a large hull's response to long waves). The riser hangs from a
gas-spring tensioner on the hull, which strokes by ``eta`` (see below), so the top tension is

    T(t) = T0 + k_t eta + k_stop (eta - clip(eta, -stroke, stroke)),   held in [0, cap T0]

(the end-stops a stiff spring ``k_stop`` beyond the stroke; the riser cannot push, ``T >= 0``; the
tensioner's relief valves cap it at ``cap T0``). ``T(t)`` replaces the pre-tension ``T`` of the
transverse terms ``T p'``, ``T q'`` of every element: the tension change crosses a real riser
(axial wave speed about 5 km/s) in a fraction of a second, fast against the waves.

Two decisions (docs/scenarios/heave.md gives the reasons and the numbers):

- the stroke is the hull's heave ``eta`` alone, not ``eta - r(l, t)``: in this model the top node
  carries the vessel (``M`` is the vessel's mass), so its vertical displacement ``r(l, t)`` is the
  hull's own slow motion (the paper's axial mode, 125 s), not the riser top moving against the
  hull; counted in the stroke, the paper's initial ``r(l) = 10 m`` alone would take 2e8 N (two
  thirds of ``T0``) off the tension at ``k_t = 2e7 N/m``;
- the tension variation does not act on the axial (vessel) equation: its reaction is taken by
  the hull, whose heave is prescribed; the model's ``EA = 2e7 N`` could not carry it through the
  strain anyway (a 10 % change of ``T0`` is a strain of 1.5).

So the model stays a riser under a prescribed, time-varying pre-tension: linear time-periodic
for one sine, the Mathieu equation for a mode. :class:`TensionerHeave` is one episode's heave
(what :meth:`RiserSimulator.set_heave` takes), :class:`HeaveTension` the task's range of sea
states (``TaskConfig(heave={...})``); :data:`LEVELS` the task suite's levels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from riser_gym._layout import KH
from riser_gym.checks import check_integer, check_number

__all__ = ["LEVELS", "LEVELS_V2", "SPECTRA", "HeaveTension", "TensionerHeave", "wave_spectrum"]

SPECTRA = ("jonswap", "pierson_moskowitz")
#: The largest stiffness [N/m] of the tensioner and of its end-stops accepted.
MAX_STIFFNESS = 1.0e10


@dataclass(frozen=True)
class TensionerHeave:
    """One episode's hull heave and tensioner.

    Args:
        amplitudes: ``a_k`` [m] of the heave's sines (at most 32), each in [0, 100].
        frequencies: ``w_k`` [rad/s], each in [0, 100].
        phases: ``phi_k`` [rad]; empty: all zero.
        tensioner_stiffness: ``k_t`` [N/m], [0, 1e10].
        stroke: the tensioner's stroke [m] each side of mid-stroke, (0, 100].
        end_stop_stiffness: ``k_stop`` [N/m] beyond the stroke, [0, 1e10].
        tension_capacity: the tension's cap as a multiple of ``T0``, [1, 10].
    """

    amplitudes: tuple[float, ...] = ()
    frequencies: tuple[float, ...] = ()
    phases: tuple[float, ...] = ()
    tensioner_stiffness: float = 2.0e7
    stroke: float = 5.0
    end_stop_stiffness: float = 1.0e8
    tension_capacity: float = 1.5

    def __post_init__(self) -> None:
        amplitudes = tuple(check_number("TensionerHeave.amplitudes", a, 0.0, 100.0) for a in self.amplitudes)
        frequencies = tuple(check_number("TensionerHeave.frequencies", w, 0.0, 100.0) for w in self.frequencies)
        phases = tuple(check_number("TensionerHeave.phases", p) for p in self.phases) or (0.0,) * len(amplitudes)
        if not len(amplitudes) == len(frequencies) == len(phases):
            raise ValueError(
                "TensionerHeave.amplitudes, frequencies and phases must have equal lengths, got "
                f"{len(amplitudes)}, {len(frequencies)}, {len(phases)}"
            )
        if len(amplitudes) > KH:
            raise ValueError(f"TensionerHeave has at most {KH} components, got {len(amplitudes)}")
        object.__setattr__(self, "amplitudes", amplitudes)
        object.__setattr__(self, "frequencies", frequencies)
        object.__setattr__(self, "phases", phases)
        for name in ("tensioner_stiffness", "end_stop_stiffness"):
            object.__setattr__(
                self, name, check_number(f"TensionerHeave.{name}", getattr(self, name), 0.0, MAX_STIFFNESS)
            )
        object.__setattr__(
            self, "stroke", check_number("TensionerHeave.stroke", self.stroke, 0.0, 100.0, low_open=True)
        )
        capacity = check_number("TensionerHeave.tension_capacity", self.tension_capacity, 1.0, 10.0)
        object.__setattr__(self, "tension_capacity", capacity)

    @classmethod
    def sinusoidal(cls, tension: float, variation: float, frequency: float, stiffness: float = 1.0e7):
        """``T(t) = T0 (1 + variation cos(frequency t))``: one heave sine (phase pi/2) of amplitude
        ``variation T0 / k_t``, no end-stop within reach, no cap (the Mathieu special case)."""
        amplitude = variation * tension / stiffness
        return cls(
            (amplitude,),
            (frequency,),
            (0.5 * math.pi,),
            tensioner_stiffness=stiffness,
            stroke=min(100.0, 2.0 * amplitude + 1.0),
            end_stop_stiffness=0.0,
            tension_capacity=10.0,
        )

    def heave(self, t) -> np.ndarray:
        """``eta(t)`` [m]."""
        t = np.asarray(t, dtype=float)
        out = np.zeros(t.shape)
        for a, w, p in zip(self.amplitudes, self.frequencies, self.phases, strict=True):
            out = out + a * np.sin(w * t + p)
        return out

    @property
    def largest_heave(self) -> float:
        """An upper bound of ``|eta(t)|`` over all t [m]."""
        return float(sum(self.amplitudes))

    def largest_tension(self, tension: float) -> float:
        """An upper bound of ``T(t)`` [N] over all t for pre-tension ``T0 = tension``."""
        eta = self.largest_heave
        free = tension + self.tensioner_stiffness * eta + self.end_stop_stiffness * max(0.0, eta - self.stroke)
        return min(free, self.tension_capacity * tension)


def wave_spectrum(omega, significant_height: float, peak_period: float, peak_enhancement: float = 3.3):
    """JONSWAP spectral density ``S(w)`` [m^2 s/rad] of the sea surface (Hasselmann et al. 1973;
    DNV-RP-C205 3.5.5): the Pierson-Moskowitz shape ``w^-5 exp(-5/4 (w_p / w)^4)`` times
    ``gamma^exp(-(w - w_p)^2 / (2 sigma^2 w_p^2))`` (``sigma`` 0.07 below the peak, 0.09 above),
    scaled so that ``int S dw = Hs^2 / 16`` over ``w > 0``. ``peak_enhancement = 1`` is Pierson-Moskowitz."""
    omega = np.asarray(omega, dtype=float)
    peak = 2.0 * math.pi / peak_period

    def shape(w):
        w = np.maximum(w, 1e-12)
        sigma = np.where(w <= peak, 0.07, 0.09)
        enhancement = peak_enhancement ** np.exp(-((w - peak) ** 2) / (2.0 * sigma**2 * peak**2))
        return w**-5.0 * np.exp(-1.25 * (peak / w) ** 4) * enhancement

    grid = np.linspace(0.2 * peak, 10.0 * peak, 20001)
    values = shape(grid)
    area = float(np.sum(0.5 * (values[1:] + values[:-1]) * np.diff(grid)))
    return significant_height**2 / 16.0 * shape(omega) / area


def _pair(name: str, value, low: float, high: float, low_open: bool = False) -> tuple[float, float]:
    try:
        a, b = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a (low, high) pair in [{low:g}, {high:g}], got {value!r}") from None
    check_number(f"{name}[0]", a, low, high, low_open=low_open)
    check_number(f"{name}[1]", b, low, high, low_open=low_open)
    if a > b:
        raise ValueError(f"{name} must be a (low, high) pair with low <= high, got {value!r}")
    return (a, b)


@dataclass(frozen=True)
class HeaveTension:
    """The task's heave scenario: the sea states each episode's :class:`TensionerHeave` is drawn from.

    Args:
        significant_height: ``Hs`` ``(low, high)`` [m] in [0, 20], uniform draw per episode.
        peak_period: ``Tp`` ``(low, high)`` [s] in [2, 30], uniform draw per episode.
        spectrum: ``"jonswap"`` or ``"pierson_moskowitz"``.
        peak_enhancement: JONSWAP's ``gamma``, [1, 10] (3.3, the North Sea's mean).
        n_components: sines of the heave, [1, 32].
        band: the components' frequency band as multiples of the peak frequency ``(low, high)``,
            in (0, 10].
        heave_response: the hull's heave per unit of sea-surface elevation, [0, 2].
        tensioner_stiffness, stroke, end_stop_stiffness, tension_capacity: as
            :class:`TensionerHeave` (fixed).

    Each episode draws ``Hs``, ``Tp``, then per component a frequency uniform in its bin of the
    band and a phase uniform in ``[0, 2 pi)`` (after the task's existing draws); the amplitudes are
    ``sqrt(2 S(w_k) dw)`` rescaled so that the heave's variance is exactly ``(R Hs / 4)^2``.
    """

    significant_height: tuple[float, float] = (2.0, 4.0)
    peak_period: tuple[float, float] = (8.0, 12.0)
    spectrum: str = "jonswap"
    peak_enhancement: float = 3.3
    n_components: int = 16
    band: tuple[float, float] = (0.7, 3.0)
    heave_response: float = 1.0
    tensioner_stiffness: float = 2.0e7
    stroke: float = 5.0
    end_stop_stiffness: float = 1.0e8
    tension_capacity: float = 1.5

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "significant_height", _pair("heave.significant_height", self.significant_height, 0.0, 20.0)
        )
        object.__setattr__(self, "peak_period", _pair("heave.peak_period", self.peak_period, 2.0, 30.0))
        if self.spectrum not in SPECTRA:
            raise ValueError(f"heave.spectrum must be one of {SPECTRA}, got {self.spectrum!r}")
        object.__setattr__(
            self, "peak_enhancement", check_number("heave.peak_enhancement", self.peak_enhancement, 1.0, 10.0)
        )
        object.__setattr__(self, "n_components", check_integer("heave.n_components", self.n_components, 1, KH))
        object.__setattr__(self, "band", _pair("heave.band", self.band, 0.0, 10.0, low_open=True))
        object.__setattr__(self, "heave_response", check_number("heave.heave_response", self.heave_response, 0.0, 2.0))
        # the tensioner's constants are checked by TensionerHeave's own ranges
        self.tensioner()

    def tensioner(self, amplitudes=(), frequencies=(), phases=()) -> TensionerHeave:
        return TensionerHeave(
            tuple(amplitudes),
            tuple(frequencies),
            tuple(phases),
            tensioner_stiffness=self.tensioner_stiffness,
            stroke=self.stroke,
            end_stop_stiffness=self.end_stop_stiffness,
            tension_capacity=self.tension_capacity,
        )

    @property
    def largest_heave(self) -> float:
        """An upper bound [m] of ``|eta(t)|`` over every draw: the amplitudes sum to at most
        ``sqrt(2 n) R Hs / 4`` (Cauchy-Schwarz, the variance fixed)."""
        return math.sqrt(2.0 * self.n_components) * self.heave_response * self.significant_height[1] / 4.0

    def largest_tension(self, tension: float) -> float:
        """An upper bound [N] of the top tension over every draw, for pre-tension ``tension``."""
        heave = self.largest_heave
        free = tension + self.tensioner_stiffness * heave + self.end_stop_stiffness * max(0.0, heave - self.stroke)
        return min(free, self.tension_capacity * tension)

    def smallest_tension(self, tension: float) -> float:
        """A lower bound [N] of the top tension over every draw, for pre-tension ``tension`` (0: some
        draw can slacken the riser)."""
        heave = self.largest_heave
        free = tension - self.tensioner_stiffness * heave - self.end_stop_stiffness * max(0.0, heave - self.stroke)
        return max(free, 0.0)

    def draw(self, rng: np.random.Generator) -> TensionerHeave:
        """One episode's :class:`TensionerHeave`."""
        height = float(rng.uniform(*self.significant_height))
        period = float(rng.uniform(*self.peak_period))
        n = self.n_components
        peak = 2.0 * math.pi / period
        low, high = self.band[0] * peak, self.band[1] * peak
        width = (high - low) / n
        frequencies = low + (np.arange(n) + rng.uniform(0.0, 1.0, n)) * width
        phases = rng.uniform(0.0, 2.0 * math.pi, n)
        gamma = 1.0 if self.spectrum == "pierson_moskowitz" else self.peak_enhancement
        amplitudes = np.sqrt(2.0 * wave_spectrum(frequencies, height, period, gamma) * width)
        variance = 0.5 * float(np.sum(amplitudes**2))
        target = (self.heave_response * height / 4.0) ** 2
        if variance > 0.0:
            amplitudes = amplitudes * math.sqrt(target / variance)
        return self.tensioner(amplitudes, frequencies, phases)


#: The task suite's heave levels: ``TaskConfig`` kwargs (JSON-safe) by sea state, training and a
#: disjoint test split (higher seas, longer periods). The riser's first transverse mode (the
#: vessel swinging, about 0.175 rad/s on the nominal plant, 0.14-0.21 rad/s over the random
#: task's plants) has its first Mathieu tongue at a heave of twice that, a 15-22 s swell: the hard
#: level is a narrow-band (JONSWAP gamma = 7) long swell there.
LEVELS = {
    "easy": {
        "train": {"heave": {"significant_height": [1.0, 2.0], "peak_period": [7.0, 9.0]}},
        "test": {"heave": {"significant_height": [2.0, 2.5], "peak_period": [9.0, 10.0]}},
    },
    "medium": {
        "train": {"heave": {"significant_height": [3.0, 5.0], "peak_period": [10.0, 13.0]}},
        "test": {"heave": {"significant_height": [5.0, 6.0], "peak_period": [13.0, 15.0]}},
    },
    "hard": {
        "train": {"heave": {"significant_height": [6.0, 8.0], "peak_period": [15.0, 18.0], "peak_enhancement": 7.0}},
        "test": {"heave": {"significant_height": [8.0, 10.0], "peak_period": [18.0, 21.0], "peak_enhancement": 7.0}},
    },
}


def _v2_heave(height: list[float], period: list[float], stiffness: float = 5.0e7, capacity: float = 1.5) -> dict:
    return {
        "heave": {
            "significant_height": height,
            "peak_period": period,
            "peak_enhancement": 10.0,
            "n_components": 4,
            "band": [0.9, 1.1],
            "tensioner_stiffness": stiffness,
            "tension_capacity": capacity,
        }
    }


#: Version 2 of the heave levels (issue 34; :mod:`riser_gym.scenarios`): inside the first Mathieu
#: tongue of the vessel-swing mode (``omega_1`` = 0.175 rad/s nominal; the mode the top end
#: damps, its top participation 1.0), a narrow-band swell (JONSWAP ``gamma = 10``, four
#: components within +-10 % of the peak) at twice its frequency (``Tp`` near 18 s), on a
#: tensioner five times the v1 one's stiffness (5e7 N/m). The tension's relative swing ``delta =
#: k_t a / T0`` (``a = sqrt(2) Hs / 4``) is 0.18-0.40, so the mode's Mathieu growth rate ``delta
#: omega_1 / 4`` (0.008-0.017 1/s) is at (easy) or above (medium, hard) its damping ``d_a / 2 M``
#: (0.008 1/s): the uncontrolled riser is parametrically unstable (tests/envs/test_heave_v2.py
#: measures the growth against the chart). No draw of any level can slacken the riser
#: (:meth:`HeaveTension.smallest_tension` on the random task's softest plant, 0.8 ``T0``, is
#: positive; tested): a slack riser has no transverse stiffness but its bending, and the current
#: and the vessel bow it past the displacement limit under every policy, a failure of the
#: tensioner rather than a control task (at the first v2 hard level, 7.5e7 N/m and 10-11 m seas,
#: 11 of 20 test episodes slackened and every policy crashed on 7; results/studies/mechanism.md).
#: The splits differ in the sea's height; the levels in it.
LEVELS_V2 = {
    "easy": {"train": _v2_heave([3.0, 3.5], [16.0, 20.0]), "test": _v2_heave([3.5, 4.0], [16.0, 20.0])},
    "medium": {"train": _v2_heave([4.5, 5.0], [16.0, 20.0]), "test": _v2_heave([5.0, 5.5], [16.0, 20.0])},
    "hard": {"train": _v2_heave([5.5, 6.25], [16.0, 20.0]), "test": _v2_heave([6.25, 6.75], [16.0, 20.0])},
}
