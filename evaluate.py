"""Score policies on the same seeded episodes, against the paper's adaptive law.

A shim for a checkout: the program is :mod:`agents.cli.evaluate` (installed as ``riser-evaluate``);
``python evaluate.py --help`` prints its usage."""

from agents.cli.evaluate import main

if __name__ == "__main__":
    main()
