"""The riser's transverse modes, their participation at the top, the current that locks each
(the v2 VIV levels' choice) and the first Mathieu tongue's heave period (the v2 heave levels').

    python -m results.studies.mechanism.participation

Per mode ``n`` of the nominal plant (:mod:`riser_gym.modes`, the closed-form characteristic
equation): its frequency; its top displacement over its largest (how much the vessel, where the
force acts, moves in the mode); the vessel's share of the mode's kinetic energy ``M X(l)^2 /
(int rho X^2 ds + M X(l)^2)``; the current speed whose shedding frequency ``2 pi St U / D`` is the
mode's (``St = 0.2``, ``D = 0.5 m``); the excitation period of the mode's first Mathieu tongue,
``2 pi / (2 omega_n)``. Prints a markdown table (quoted in docs/suite.md).
"""

from __future__ import annotations

import math

import numpy as np

from riser_gym import modes
from riser_gym.params import RiserParams
from riser_gym.wake import WakeOscillator


def rows(count: int = 5) -> list[dict]:
    params = RiserParams()
    s = np.linspace(0.0, params.l, 4001)
    wake = WakeOscillator()
    out = []
    for n, omega in enumerate(modes.transverse_frequencies(params, count), start=1):
        shape = modes.transverse_mode_shape(params, omega, s)
        riser = np.trapezoid(params.rho * shape**2, s)
        vessel = params.M * shape[-1] ** 2
        out.append(
            {
                "mode": n,
                "omega": float(omega),
                "top_over_largest": float(abs(shape[-1]) / np.abs(shape).max()),
                "vessel_share": float(vessel / (riser + vessel)),
                "lock_in_speed": float(omega * wake.diameter / (2.0 * math.pi * wake.strouhal)),
                "tongue_period": float(2.0 * math.pi / (2.0 * omega)),
            }
        )
    return out


def main() -> None:
    print(
        "| mode | omega [rad/s] | top / largest displacement | vessel's energy share | lock-in U [m/s] "
        "| 1st tongue period [s] |"
    )
    print("|---|---|---|---|---|---|")
    for r in rows():
        print(
            f"| {r['mode']} | {r['omega']:.3f} | {r['top_over_largest']:.4f} | {r['vessel_share']:.4f} | "
            f"{r['lock_in_speed']:.2f} | {r['tongue_period']:.1f} |"
        )


if __name__ == "__main__":
    main()
