"""Disturbances acting on the riser-vessel system (MODEL.md, "Distributed disturbances").

Two kinds, both functions of ``(s, t)`` alone, bounded as the paper's Assumption 1 needs:

* :class:`VesselDisturbance`: forces ``d_p, d_q, d_r`` [N] on the vessel, each a mean plus
  a sum of sines. ``"paper"`` is Section IV's, ``"none"`` is zero.
* :class:`CurrentLoad`: a sheared ocean current giving distributed loads ``f_p, f_q`` [N/m]:
  in-line drag ``1/2 rho_w C_D D U^2`` along the heading and vortex-shedding lift
  ``1/2 rho_w C_L D U^2 sin(w_v t + phase)`` across it, with
  ``U(s, t) = U_top (a + (1 - a) s / l) (1 + eps sin(w_m t))`` and
  ``w_v = 2 pi St U_mean / D`` from the depth-mean speed. ``f_r = 0``.
  ``"current"`` is the project's default, ``"none"`` is zero.

The simulator evaluates both inside its kernel at every internal step; the ``__call__``
methods here are the plain reference used by tests and analysis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "CurrentLoad",
    "SineSeries",
    "VesselDisturbance",
    "resolve_distributed_load",
    "resolve_vessel_disturbance",
]

MAX_SINE_TERMS = 8


def _finite(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


@dataclass(frozen=True)
class SineSeries:
    """``mean + sum_k amplitudes[k] * sin(frequencies[k] * t + phases[k])``.

    Args:
        mean: constant part [N].
        amplitudes: amplitudes [N].
        frequencies: angular frequencies [rad/s], non-negative.
        phases: phases [rad]; empty means all zero.
    """

    mean: float = 0.0
    amplitudes: tuple[float, ...] = ()
    frequencies: tuple[float, ...] = ()
    phases: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "mean", _finite("SineSeries.mean", self.mean))
        amplitudes = tuple(_finite("SineSeries.amplitudes", a) for a in self.amplitudes)
        frequencies = tuple(_finite("SineSeries.frequencies", w) for w in self.frequencies)
        phases = tuple(_finite("SineSeries.phases", f) for f in self.phases) or (0.0,) * len(amplitudes)
        if not len(amplitudes) == len(frequencies) == len(phases):
            raise ValueError(
                "SineSeries.amplitudes, frequencies and phases must have equal lengths, got "
                f"{len(amplitudes)}, {len(frequencies)}, {len(phases)}"
            )
        if len(amplitudes) > MAX_SINE_TERMS:
            raise ValueError(f"SineSeries has at most {MAX_SINE_TERMS} terms, got {len(amplitudes)}")
        if any(w < 0.0 for w in frequencies):
            raise ValueError(f"SineSeries.frequencies must be >= 0, got {frequencies}")
        object.__setattr__(self, "amplitudes", amplitudes)
        object.__setattr__(self, "frequencies", frequencies)
        object.__setattr__(self, "phases", phases)

    @property
    def bound(self) -> float:
        """An upper bound of ``|value(t)|`` over all t (Assumption 1's D)."""
        return abs(self.mean) + sum(abs(a) for a in self.amplitudes)

    def __call__(self, t: float | np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        out = np.full(t.shape, self.mean)
        for a, w, f in zip(self.amplitudes, self.frequencies, self.phases, strict=True):
            out = out + a * np.sin(w * t + f)
        return out


@dataclass(frozen=True)
class VesselDisturbance:
    """Forces ``(d_p, d_q, d_r)`` [N] on the vessel, one :class:`SineSeries` per axis."""

    p: SineSeries = field(default_factory=SineSeries)
    q: SineSeries = field(default_factory=SineSeries)
    r: SineSeries = field(default_factory=SineSeries)

    def __post_init__(self) -> None:
        for axis in "pqr":
            if not isinstance(getattr(self, axis), SineSeries):
                raise ValueError(f"VesselDisturbance.{axis} must be a SineSeries")

    @classmethod
    def paper(cls) -> VesselDisturbance:
        """Section IV: ``d_p = d_q = (1 + 0.2 sin 0.7t + 0.1 sin 0.5t + 0.1 sin 0.9t) 1e5``,
        ``d_r = (3 + 0.2 sin 0.5t) 1e4``."""
        horizontal = SineSeries(1.0e5, (0.2e5, 0.1e5, 0.1e5), (0.7, 0.5, 0.9))
        return cls(p=horizontal, q=horizontal, r=SineSeries(3.0e4, (0.2e4,), (0.5,)))

    @classmethod
    def none(cls) -> VesselDisturbance:
        return cls()

    @property
    def axes(self) -> tuple[SineSeries, SineSeries, SineSeries]:
        return (self.p, self.q, self.r)

    @property
    def bound(self) -> np.ndarray:
        """Per-axis bounds ``(D_p, D_q, D_r)`` [N] of Assumption 1."""
        return np.array([axis.bound for axis in self.axes])

    def __call__(self, t: float | np.ndarray) -> np.ndarray:
        """Forces at time(s) ``t``, shape ``(3,) + t.shape``."""
        return np.stack([axis(t) for axis in self.axes])


@dataclass(frozen=True)
class CurrentLoad:
    """A sheared ocean current's drag and vortex-shedding lift on the riser.

    Args:
        surface_speed: ``U_top`` [m/s], current speed at the surface, >= 0.
        heading: ``theta`` [rad], direction of the current in the p-q plane (0 is +p).
        shear_floor: ``a``, speed at the seabed as a fraction of ``U_top``, in [0, 1].
        modulation: ``eps``, relative slow modulation of the speed, in [0, 1).
        modulation_frequency: ``w_m`` [rad/s], >= 0.
        water_density: ``rho_w`` [kg/m^3], > 0.
        diameter: ``D`` [m], hydrodynamic diameter, > 0.
        drag_coefficient: ``C_D``, >= 0.
        lift_coefficient: ``C_L``, >= 0.
        strouhal: ``St``, > 0.
        lift_phase: phase of the lift oscillation [rad].
    """

    surface_speed: float = 1.0
    heading: float = 0.0
    shear_floor: float = 0.2
    modulation: float = 0.1
    modulation_frequency: float = 0.1
    water_density: float = 1025.0
    diameter: float = 0.5
    drag_coefficient: float = 1.2
    lift_coefficient: float = 0.8
    strouhal: float = 0.2
    lift_phase: float = 0.0

    # name: (low, high, low_closed, high_closed)
    _RANGES = {
        "surface_speed": (0.0, math.inf, True, False),
        "shear_floor": (0.0, 1.0, True, True),
        "modulation": (0.0, 1.0, True, False),
        "modulation_frequency": (0.0, math.inf, True, False),
        "water_density": (0.0, math.inf, False, False),
        "diameter": (0.0, math.inf, False, False),
        "drag_coefficient": (0.0, math.inf, True, False),
        "lift_coefficient": (0.0, math.inf, True, False),
        "strouhal": (0.0, math.inf, False, False),
    }

    def __post_init__(self) -> None:
        for name in self.__dataclass_fields__:
            value = _finite(f"CurrentLoad.{name}", getattr(self, name))
            object.__setattr__(self, name, value)
            if name not in self._RANGES:
                continue
            low, high, low_closed, high_closed = self._RANGES[name]
            above_low = value >= low if low_closed else value > low
            below_high = value <= high if high_closed else value < high
            if not (above_low and below_high):
                interval = f"{'[' if low_closed else '('}{low}, {high}{']' if high_closed else ')'}"
                raise ValueError(f"CurrentLoad.{name} must be in {interval}, got {value}")

    @classmethod
    def none(cls) -> CurrentLoad:
        return cls(surface_speed=0.0)

    @property
    def mean_speed(self) -> float:
        """Depth-mean speed ``U_top (1 + a) / 2`` [m/s] (without the slow modulation)."""
        return self.surface_speed * (1.0 + self.shear_floor) / 2.0

    @property
    def shedding_frequency(self) -> float:
        """Vortex-shedding angular frequency ``w_v = 2 pi St U_mean / D`` [rad/s]."""
        return 2.0 * math.pi * self.strouhal * self.mean_speed / self.diameter

    def speed_profile(self, s: np.ndarray, l: float) -> np.ndarray:  # noqa: E741  (the paper's riser length l)
        """Time-independent speed profile ``U_top (a + (1 - a) s / l)`` [m/s]."""
        s = np.asarray(s, dtype=float)
        return self.surface_speed * (self.shear_floor + (1.0 - self.shear_floor) * s / l)

    def dynamic_pressure_profile(self, s: np.ndarray, l: float) -> np.ndarray:  # noqa: E741  (the paper's riser length l)
        """``1/2 rho_w D U(s)^2`` [N/m] per unit force coefficient, without modulation."""
        return 0.5 * self.water_density * self.diameter * self.speed_profile(s, l) ** 2

    def time_factors(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(g, sin(w_v t + phase))`` with ``g = (1 + eps sin(w_m t))^2``."""
        t = np.asarray(t, dtype=float)
        g = (1.0 + self.modulation * np.sin(self.modulation_frequency * t)) ** 2
        return g, np.sin(self.shedding_frequency * t + self.lift_phase)

    def __call__(self, s: np.ndarray, t: float, l: float) -> np.ndarray:  # noqa: E741  (the paper's riser length l)
        """Distributed load ``(f_p, f_q, f_r)(s, t)`` [N/m], shape ``(3, len(s))``."""
        g, lift = self.time_factors(t)
        q = self.dynamic_pressure_profile(s, l) * g
        drag, cross = self.drag_coefficient * q, self.lift_coefficient * q * lift
        cos_h, sin_h = math.cos(self.heading), math.sin(self.heading)
        return np.stack([drag * cos_h - cross * sin_h, drag * sin_h + cross * cos_h, 0.0 * q])


_VESSEL_NAMES = {"paper": VesselDisturbance.paper, "none": VesselDisturbance.none}
_LOAD_NAMES = {"current": CurrentLoad, "none": CurrentLoad.none}


def resolve_vessel_disturbance(value: str | VesselDisturbance) -> VesselDisturbance:
    """A :class:`VesselDisturbance` from a name (``"paper"``, ``"none"``) or an instance."""
    if isinstance(value, VesselDisturbance):
        return value
    if isinstance(value, str) and value in _VESSEL_NAMES:
        return _VESSEL_NAMES[value]()
    raise ValueError(f"vessel_disturbance must be one of {sorted(_VESSEL_NAMES)} or a VesselDisturbance, got {value!r}")


def resolve_distributed_load(value: str | CurrentLoad) -> CurrentLoad:
    """A :class:`CurrentLoad` from a name (``"current"``, ``"none"``) or an instance."""
    if isinstance(value, CurrentLoad):
        return value
    if isinstance(value, str) and value in _LOAD_NAMES:
        return _LOAD_NAMES[value]()
    raise ValueError(f"distributed_load must be one of {sorted(_LOAD_NAMES)} or a CurrentLoad, got {value!r}")
