"""Physical parameters of the riser-vessel system (Section IV of the paper, MODEL.md)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

__all__ = ["RiserParams"]


@dataclass(frozen=True)
class RiserParams:
    """Parameters of the 3-D riser-vessel model, named after the paper's symbols.

    Defaults are the paper's Section IV values (MODEL.md, "Parameters"). All must be
    finite; ``l, EI, EA, T, rho, M`` strictly positive, the damping ``c, d_a`` non-negative.

    Attributes:
        l: riser length [m].
        EI: bending stiffness [N m^2].
        EA: axial stiffness [N].
        T: tension [N].
        rho: mass per unit length [kg/m].
        c: distributed (structural/hydrodynamic) damping [N s/m^2].
        d_a: vessel damping [N s/m].
        M: vessel mass [kg].
    """

    l: float = 1000.0  # noqa: E741  (the paper's riser length l)
    EI: float = 1.5e7
    EA: float = 2.0e7
    T: float = 3.0e8
    rho: float = 500.0
    c: float = 1.0
    d_a: float = 1.5e5
    M: float = 9.6e6

    _POSITIVE = ("l", "EI", "EA", "T", "rho", "M")
    _NON_NEGATIVE = ("c", "d_a")

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"RiserParams.{field.name} must be a real number, got {value!r}")
            if not math.isfinite(value):
                raise ValueError(f"RiserParams.{field.name} must be finite, got {value!r}")
            if field.name in self._POSITIVE and value <= 0.0:
                raise ValueError(f"RiserParams.{field.name} must be > 0, got {value!r}")
            if field.name in self._NON_NEGATIVE and value < 0.0:
                raise ValueError(f"RiserParams.{field.name} must be >= 0, got {value!r}")
            object.__setattr__(self, field.name, float(value))

    @property
    def transverse_wave_speed(self) -> float:
        """String wave speed sqrt(T / rho) [m/s]."""
        return math.sqrt(self.T / self.rho)

    @property
    def axial_wave_speed(self) -> float:
        """Axial wave speed sqrt(EA / rho) [m/s]."""
        return math.sqrt(self.EA / self.rho)

    def replace(self, **changes: float) -> RiserParams:
        """A copy with some fields changed (validated like the constructor)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, float]:
        return dataclasses.asdict(self)
