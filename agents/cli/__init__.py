"""The command-line programs: ``riser-train`` (``python train.py``), ``riser-evaluate``
(``python evaluate.py``) and ``riser-sweep`` (``python sweep.py``). The top-level scripts of a
checkout are thin shims onto these modules, so an installed package (``pip install .``, not
editable) has the same programs."""
