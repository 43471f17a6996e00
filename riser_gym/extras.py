"""The optional extras of ``pyproject.toml``, the modules each provides, and a one-line error that
names the extra when one is missing.

The env package needs only its core dependencies; training, sweeps and rendering need an extra
(``pip install "riser-gym[rl]"``). Each entry point calls :func:`require` before it reads or
writes anything, so a missing extra is a single line that says what to install, not a
``ModuleNotFoundError`` traceback after a run directory has been half written.
``tests/project/test_install.py`` checks this table against ``pyproject.toml``.
"""

from __future__ import annotations

import importlib.util

__all__ = ["EXTRAS", "MissingExtra", "missing_modules", "require"]

#: The top-level modules each extra installs (the import names of its distributions).
EXTRAS: dict[str, tuple[str, ...]] = {
    "rl": (
        *("stable_baselines3", "sb3_contrib", "torch", "tensorboard", "tqdm", "rich", "matplotlib", "yaml"),
        *("rliable", "pandas", "threadpoolctl"),
    ),
    "render": ("matplotlib",),
    "distributed": ("ray", "yaml"),
    "clients": ("torchrl", "rl_zoo3"),
    "dev": ("pytest", "ruff"),
    "jax": ("sbx", "jax"),
}


class MissingExtra(ImportError):
    """An optional extra that a program needs is not installed; the message says how to install it."""


def missing_modules(extra: str) -> list[str]:
    """The modules of ``extra`` that cannot be imported here (found without importing them)."""
    if extra not in EXTRAS:
        raise ValueError(f"extra must be one of {sorted(EXTRAS)}, got {extra!r}")
    missing = []
    for module in EXTRAS[extra]:
        try:
            found = importlib.util.find_spec(module) is not None
        except (ImportError, ValueError):  # a broken or half-removed install counts as missing
            found = False
        if not found:
            missing.append(module)
    return missing


def require(*extras: str, what: str) -> None:
    """Raise :class:`MissingExtra` naming the first of ``extras`` that is not fully installed.

    Args:
        extras: names of ``pyproject.toml``'s optional dependencies, e.g. ``"rl"``.
        what: the program or feature that needs them, for the message (``"train.py"``).
    """
    for extra in extras:
        missing = missing_modules(extra)
        if missing:
            raise MissingExtra(
                f"{what} needs the [{extra}] extra (missing: {', '.join(missing)}); "
                f'install it: pip install "riser-gym[{extra}]" (in a checkout: pip install -e ".[{extra}]")'
            )
