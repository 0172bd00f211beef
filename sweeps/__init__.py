"""Design-of-experiments sweeps: config designs -> one job per point -> summary table.

- :mod:`sweeps.design`: expansion of the ``sweeps`` config section into points
  with stable ids, and their validation (:func:`sweeps.design.plan`).
- :mod:`sweeps.point`: one point's run through the stages' command lines.
- :mod:`sweeps.collect`: ``summary.csv`` and ``summary.png`` of a design.
"""
