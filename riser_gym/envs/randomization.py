"""Domain randomisation of the riser-vessel task: what is drawn at each reset, and from where.

Every draw comes from the ``rng`` passed in (the env's seeded ``np_random``), in a fixed
order, so the same seed gives the same episode. The nominal (paper) case lies inside every
range: all scales include 1, the phases include 0, the current range includes 1 m/s at
heading 0, and the initial-shape family contains the paper's ``p = q = r = 10 s / l``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from riser_gym import modes
from riser_gym.checks import check_integer
from riser_gym.disturbances import CurrentLoad, SineSeries, VesselDisturbance
from riser_gym.params import RiserParams

__all__ = ["DomainRandomization", "EpisodeDraw"]


#: The allowed ranges of :class:`DomainRandomization`'s fields, far beyond any sensible task: a
#: scale of the stiffness shrinks the simulator's step (and the speed) with its square root, and
#: every mode is a frequency search at each reset, so both are bounded.
MAX_SCALE = 100.0
MAX_CURRENT_SPEED = 10.0  # [m/s]
MAX_AMPLITUDE = 1.0e3  # [m], of the initial shape's offset and mode amplitudes
MAX_MODES = 100


def _interval(name: str, bounds, positive: bool = False, bound: float = MAX_AMPLITUDE) -> tuple[float, float]:
    try:
        low, high = (float(b) for b in bounds)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"DomainRandomization.{name} must be a (low, high) pair, got {bounds!r}") from None
    lowest = 0.0 if positive else -bound
    finite = math.isfinite(low) and math.isfinite(high)
    if not finite or low > high or (positive and low <= 0) or low < lowest or high > bound:
        kind = f"in (0, {bound:g}]" if positive else f"in [{lowest:g}, {bound:g}]"
        raise ValueError(f"DomainRandomization.{name} must be a (low, high) pair {kind}, low <= high, got {bounds!r}")
    return (low, high)


@dataclass(frozen=True)
class EpisodeDraw:
    """One episode's plant: parameters, disturbances and initial displacement ``(3, N + 1)`` [m]."""

    params: RiserParams
    vessel_disturbance: VesselDisturbance
    distributed_load: CurrentLoad
    displacement: np.ndarray


@dataclass(frozen=True)
class DomainRandomization:
    """Ranges of the random task. Scales multiply the nominal value; uniform unless noted.

    Attributes:
        mass_scale: vessel mass ``M``.
        tension_scale: top tension ``T``.
        axial_stiffness_scale: ``EA``.
        bending_stiffness_scale: ``EI``.
        damping_scale: ``c`` and ``d_a``, each drawn log-uniformly and independently.
        disturbance_mean_scale: the mean of each vessel-disturbance axis.
        disturbance_amplitude_scale: each sine amplitude of the vessel disturbance.
        disturbance_frequency_scale: each sine frequency of the vessel disturbance.
        (phases: each uniform in ``[0, 2 pi)``, drawn independently per axis and term.)
        current_speed: surface speed ``U_top`` [m/s] of the ``current`` load.
        (heading: uniform in ``[-pi, pi)``.)
        top_offset: amplitude [m] of the straight-line shape ``s / l`` on each axis.
        transverse_mode_amplitude: amplitude [m] (``max |X| = 1`` scaling) of each of the
            transverse modes 2..``n_transverse_modes`` on p and q.
        axial_mode_amplitude: likewise for the axial modes 2..``n_axial_modes`` on r.

    Every range is a finite ``(low, high)`` pair: scales in ``(0, 100]`` (``[-100, 100]`` for
    the disturbance's mean and amplitude scales), ``current_speed`` in ``[0, 10]`` m/s, offsets and amplitudes in
    ``[-1000, 1000]`` m; ``n_transverse_modes`` and ``n_axial_modes`` in ``[1, 100]``.

    The first (vessel-swing) linear mode of each direction is within 0.33 % of the straight
    line ``s / l`` on the nominal plant (0.41 % at the lightest vessel of the ranges); the line
    stands in for it, so that the paper's initial shape is exactly in the family.
    """

    mass_scale: tuple[float, float] = (0.8, 1.2)
    tension_scale: tuple[float, float] = (0.8, 1.2)
    axial_stiffness_scale: tuple[float, float] = (0.8, 1.2)
    bending_stiffness_scale: tuple[float, float] = (0.8, 1.2)
    damping_scale: tuple[float, float] = (0.5, 2.0)
    disturbance_mean_scale: tuple[float, float] = (0.5, 1.5)
    disturbance_amplitude_scale: tuple[float, float] = (0.5, 1.5)
    disturbance_frequency_scale: tuple[float, float] = (0.8, 1.2)
    current_speed: tuple[float, float] = (0.0, 1.5)
    top_offset: tuple[float, float] = (-10.0, 10.0)
    transverse_mode_amplitude: tuple[float, float] = (-0.5, 0.5)
    axial_mode_amplitude: tuple[float, float] = (-0.1, 0.1)
    n_transverse_modes: int = 4
    n_axial_modes: int = 3

    _POSITIVE = (
        "mass_scale",
        "tension_scale",
        "axial_stiffness_scale",
        "bending_stiffness_scale",
        "damping_scale",
        "disturbance_frequency_scale",
    )

    def __post_init__(self) -> None:
        for name in self.__dataclass_fields__:
            if name.startswith("n_"):
                value = getattr(self, name)
                check_integer(f"DomainRandomization.{name}", value, 1, MAX_MODES)
                continue
            if name.endswith("_scale"):
                bound = MAX_SCALE
            elif name == "current_speed":
                bound = MAX_CURRENT_SPEED
            else:
                bound = MAX_AMPLITUDE
            bounds = _interval(name, getattr(self, name), positive=name in self._POSITIVE, bound=bound)
            object.__setattr__(self, name, bounds)
        if self.current_speed[0] < 0:
            raise ValueError(f"DomainRandomization.current_speed must be >= 0, got {self.current_speed}")

    def stiffest(self, nominal: RiserParams) -> RiserParams:
        """The plant in the ranges with the smallest stable time step (largest T, EA, EI)."""
        return nominal.replace(
            T=nominal.T * self.tension_scale[1],
            EA=nominal.EA * self.axial_stiffness_scale[1],
            EI=nominal.EI * self.bending_stiffness_scale[1],
        )

    def draw(
        self,
        rng: np.random.Generator,
        nominal: RiserParams,
        vessel: VesselDisturbance,
        load: CurrentLoad,
        s: np.ndarray,
    ) -> EpisodeDraw:
        """Draw one episode around the nominal ``params``, ``vessel`` disturbance and ``load``."""

        def uniform(bounds):
            return float(rng.uniform(*bounds))

        def log_uniform(bounds):
            return float(math.exp(rng.uniform(math.log(bounds[0]), math.log(bounds[1]))))

        params = nominal.replace(
            M=nominal.M * uniform(self.mass_scale),
            T=nominal.T * uniform(self.tension_scale),
            EA=nominal.EA * uniform(self.axial_stiffness_scale),
            EI=nominal.EI * uniform(self.bending_stiffness_scale),
            c=nominal.c * log_uniform(self.damping_scale),
            d_a=nominal.d_a * log_uniform(self.damping_scale),
        )
        axes = []
        for axis in vessel.axes:
            n = len(axis.amplitudes)
            axes.append(
                SineSeries(
                    mean=axis.mean * uniform(self.disturbance_mean_scale),
                    amplitudes=tuple(np.asarray(axis.amplitudes) * rng.uniform(*self.disturbance_amplitude_scale, n)),
                    frequencies=tuple(np.asarray(axis.frequencies) * rng.uniform(*self.disturbance_frequency_scale, n)),
                    phases=tuple(rng.uniform(0.0, 2.0 * math.pi, n)),
                )
            )
        vessel_draw = VesselDisturbance(*axes)
        speed = uniform(self.current_speed) if load.surface_speed > 0 else 0.0
        heading = float(rng.uniform(-math.pi, math.pi))
        load_draw = CurrentLoad(
            **{
                **{f: getattr(load, f) for f in load.__dataclass_fields__},
                "surface_speed": speed,
                "heading": heading,
            }
        )
        return EpisodeDraw(params, vessel_draw, load_draw, self._initial_shape(rng, params, s))

    def _initial_shape(self, rng: np.random.Generator, params: RiserParams, s: np.ndarray) -> np.ndarray:
        line = s / params.l
        shape = np.outer(rng.uniform(*self.top_offset, 3), line)
        if self.n_transverse_modes > 1:
            omegas = modes.transverse_frequencies(params, self.n_transverse_modes)[1:]
            shapes = np.stack([modes.transverse_mode_shape(params, w, s) for w in omegas])
            shape[:2] += rng.uniform(*self.transverse_mode_amplitude, (2, len(omegas))) @ shapes
        if self.n_axial_modes > 1:
            omegas = modes.axial_frequencies(params, self.n_axial_modes)[1:]
            shapes = np.stack([modes.axial_mode_shape(params, w, s) for w in omegas])
            shape[2] += rng.uniform(*self.axial_mode_amplitude, len(omegas)) @ shapes
        shape[:, 0] = 0.0  # pinned at the seabed (the shapes vanish there up to rounding)
        return shape
