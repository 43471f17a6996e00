"""The command-line programs: ``riser-train`` (``python train.py``), ``riser-evaluate``
(``python evaluate.py``) and ``riser-sweep`` (``python sweep.py``). The top-level scripts of a
checkout are thin shims onto these modules, so an installed package (``pip install .``, not
editable) has the same programs."""

from __future__ import annotations

import json


def parse_env_kwargs(text: str) -> dict:
    """``--env-kwargs``: a JSON object of the task's keyword arguments; a ``ValueError`` naming the
    flag otherwise (train.py and evaluate.py both take it)."""
    try:
        value = json.loads(text)
    except ValueError as error:
        raise ValueError(f"--env-kwargs must be a JSON object, got {text!r} ({error})") from None
    if not isinstance(value, dict):
        raise ValueError(f"--env-kwargs must be a JSON object, got {text!r}")
    return value
