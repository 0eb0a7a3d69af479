"""Sweeps and calibration: many runs of one case with some keys varied.

- :mod:`.members`  ``--vary KEY=SPEC`` parsing, the Cartesian product, folder names, up-front validation
- :mod:`.runner`   run members (process pool or Dask cluster), skipping the complete ones
- :mod:`.table`    ``sweep.csv`` and the metric plot
- :mod:`.driver`   ``run_sweep``: the whole ``ispher sweep`` command
- :mod:`.calibrate` bracketing search of one key against a target
- :mod:`.measures` error measures against a reference (series RMS, peak in a window), shared with ``ispher study``

Nothing heavy is imported here: numba and the solver load in the worker processes.
"""
from .members import Member, SweepError, Variation, expand, parse_spec, parse_vary, resolve_members

__all__ = ["Member", "SweepError", "Variation", "expand", "parse_spec", "parse_vary", "resolve_members"]
