"""The benchmark's results pipeline: the manifest of committed experiments (``experiments.yaml``,
read by :mod:`results.manifest`), the trainer that makes the models (:mod:`results.train`,
``bash results/train.sh``), and the tables and figures generated from their held-out evaluations
(:mod:`results.reproduce`, :mod:`results.aggregate`, :mod:`results.suite`, the curves). The
studies that found the recipes keep their pages and scripts in ``results/studies/``. A package so
that its modules share the manifest's reader; not installed with riser-gym."""
