"""Limits the tests share.

:data:`HANG_GUARD_S` bounds a subprocess only so that a hung one cannot stall the suite forever: it
is far above what any of them needs on a loaded 2-core machine (the slowest, an rl-zoo3 training
run, takes about two minutes alone), so a busy machine never fails a correct test. Progress is
checked by what the process writes (checkpoints, return codes), never by elapsed time.

The cross-program tolerances (:func:`assert_programs_agree`) are derived, not tuned. The numba
kernel, the numpy reference and the torch backend are different floating-point programs of one
scheme (other summation orders, other ``sin``, SIMD kernels picked per CPU), so their states part
by rounding that the scheme then carries from step to step. :data:`DRIFT` is that parting,
measured: per scenario and field, the affine envelope ``floor + per_step * n_steps`` (in units of
``eps``, relative to the field's largest magnitude) of every program's difference to the numba
kernel's, over 16 draws of each task and horizons of 1 to 300 control periods, on this machine's
CPU paths and on the plain x86-64 ones (numba for a generic CPU, torch's, numpy's and their BLAS'
non-AVX kernels; that run draws its own tasks, so the plants' own rounding is in its figures).
``python benchmarks/cross_backend.py`` measures and prints it (numpy 2.4.6, numba 0.68.1, torch
2.13.0+cpu, AMD EPYC with AVX-512). ``floor`` is what a few steps give: the
tension's ``T p'`` terms nearly cancel between neighbouring elements, so the forces' rounding,
small against the tension, is large against their sum, and the velocity and the wake's coupling
acceleration carry it (10^3 to 10^5 eps) where the displacement, integrated from them, does not.
``per_step`` is the growth after it: 0.04 to 0.75 eps per step for the displacement, the VIV task
within that (the wake's limit cycle is stable in amplitude: over 3000 steps the wake's
differences stayed near their floor instead of growing away), so a longer test allows
proportionally more. The numba kernel itself was bit for bit the same program on both CPU paths
(no fast-math, so no FMA contraction) on the same state (measured with the BLAS left native, so
that both runs drew the same tasks), except where it calls ``sin`` per step (the heave tension).

A tolerance is that envelope at the test's horizon times :data:`CROSS_PROGRAM_MARGIN`. The tests'
own batches are other configurations than the measured draws (the wake test's sheared and
stepped currents parted their velocities by 1.4 times the envelope, the others stayed within it),
and other CPUs, library builds or the GPU are other programs again; 10 covers both. Even so the
bound stays below 1e-9 of the field at the tests' horizons, far below what a wrong scheme gives:
a relative change of 1e-9 in the tension or the riser's mass parts the states by 1e-10 within a
second (1000 times the bound), and even 1e-6 in the bending stiffness, which barely acts in a
second, shows above it. Comparisons of one compiled program with itself (same seed, batch and
single env, a pickle round trip) stay exact.
"""

from __future__ import annotations

import numpy as np

HANG_GUARD_S = 3600.0

EPS = float(np.finfo(np.float64).eps)
#: The factor over the measured envelope (see the module docstring for why 10).
CROSS_PROGRAM_MARGIN = 10.0
#: ``(floor, per_step)`` in eps per scenario and field: how far two floating-point programs'
#: fields part after ``n_steps`` internal steps, relative to the field's largest magnitude, is at
#: most ``eps * (floor + per_step * n_steps)``. Measured by ``benchmarks/cross_backend.py``
#: (its last table, rounded up to two figures); the scenarios are its tasks' simulators (the
#: actuator and sensor-fault tasks step the ``random`` one and act outside it).
DRIFT: dict[str, dict[str, tuple[float, float]]] = {
    "nominal": {"displacement": (3.8, 0.037), "velocity": (32000.0, 0.0)},
    "random": {"displacement": (0.0, 0.75), "velocity": (2800.0, 9.6)},
    "viv": {
        "displacement": (0.0, 0.48),
        "velocity": (3000.0, 2.5),
        "wake_variable": (520.0, 0.12),
        "wake_rate": (6200.0, 1.8),
        "wake_acceleration": (330000.0, 110.0),
    },
    "heave": {"displacement": (0.0, 0.39), "velocity": (9600.0, 2.0)},
}

#: One evaluation of the same formula by two programs, no steps carried (the heave's tension at a
#: time, the thrusters' force for a command, a cost on a state): a handful of roundings of eps/2
#: each, amplified by the formula's cancellation, far under the 4500 eps of 1e-12 (the tension's
#: sines and the forces measured equal, the costs 1 eps apart).
EVALUATION_RTOL = 1e-12
#: One float32 ulp, relative. An env's observation is its float64 value rounded to float32 (half
#: an ulp off), or rounded the other way where another program's float64 value lies across the
#: rounding boundary (one ulp); measured: 0.99 of half an ulp at most.
FLOAT32_ULP = 2.0**-23


def assert_observations_agree(actual, observed, readback: float = 0.0) -> None:
    """``actual``, another program's float64 observation, rounds to the env's float32 ``observed``:
    within one float32 ulp of each value, and of the largest value for those near zero (their
    float64 values part by the states' drift, below 1e-12 of the largest at the tests' horizons).
    ``readback`` adds an absolute error the caller derived (a sample read back from a float32
    observation, say)."""
    observed = np.asarray(observed, dtype=np.float64)
    atol = FLOAT32_ULP * float(np.abs(observed).max()) + readback
    np.testing.assert_allclose(actual, observed, rtol=FLOAT32_ULP, atol=atol)


def drift(field: str, n_steps: int, *scenarios: str) -> float:
    """The largest relative parting of two programs' ``field`` after ``n_steps`` steps (times the
    margin): the envelope of the scenario whose bound is largest at that horizon (a batch that
    mixes scenarios names each of them)."""
    if not scenarios:
        raise ValueError("name at least one scenario of DRIFT")
    bounds = [DRIFT[name][field][0] + DRIFT[name][field][1] * n_steps for name in scenarios if field in DRIFT[name]]
    if not bounds:
        raise ValueError(f"no scenario of {scenarios} has a measured drift of {field!r}")
    return CROSS_PROGRAM_MARGIN * EPS * max(bounds)


def assert_programs_agree(actual, desired, n_steps: int, field: str, *scenarios: str) -> None:
    """``actual`` and ``desired``, one field of two floating-point programs' states after
    ``n_steps`` internal steps, agree to :func:`drift` times the field's largest magnitude."""
    desired = np.asarray(desired)
    scale = float(np.abs(desired).max())
    assert scale > 0.0, f"{field} is zero everywhere: nothing to compare"
    atol = drift(field, n_steps, *scenarios) * scale
    np.testing.assert_allclose(
        actual,
        desired,
        rtol=0,
        atol=atol,
        err_msg=f"{field} after {n_steps} steps, {scenarios}: allowed {atol / scale / EPS:.3g} eps of {scale:.3g}",
    )
