"""Train an SB3 agent on a riser task, with checkpoints, resume and periodic evaluation
against the paper's adaptive law.

A shim for a checkout: the program is :mod:`agents.cli.train` (installed as ``riser-train``);
``python train.py --help`` prints its usage."""

from agents.cli.train import main

if __name__ == "__main__":
    main()
