"""Speed-accuracy studies: many runs of one case at varied resolution, each measured against a reference.

- :mod:`.reference` ``--reference`` / ``--window`` parsing and the error measures (peak, series RMS, finest member)
- :mod:`.pareto`    the Pareto front of (wall time, error)
- :mod:`.report`    ``study.csv`` and ``study.png``
- :mod:`.driver`    ``run_study``: the whole ``ispher study`` command (the members run as a sweep)
- :mod:`.ensemble`  ``run_ensemble``: ``ispher ensemble``, runs started 1e-6 D0 apart and the peak of their mean

Nothing heavy is imported here.
"""
from .pareto import pareto_front
from .reference import Reference, parse_reference, parse_window

__all__ = ["Reference", "pareto_front", "parse_reference", "parse_window"]
