"""The unit tests of the compiled kernels, run again as plain Python (``NUMBA_DISABLE_JIT=1``).

STYLE.md asks that unit tests also run with the JIT disabled: the same kernel source then runs
in the interpreter, so coverage tools see it and a failure has a readable traceback, and a
kernel that works only because of numba's semantics (wraparound, integer types, prange) is
caught. The files below are the ones whose tests exercise the kernels on small sets; the
physics tests (whole runs) would take hours in plain Python.
"""
import os
import subprocess
import sys
from pathlib import Path

import numba
import pytest

HERE = Path(__file__).resolve().parent
UNIT_FILES = ["test_kernel.py", "test_neighbours.py", "test_operators.py", "test_ghosts.py",
              "test_turbulence.py", "test_ppe.py"]


@pytest.mark.skipif(numba.config.DISABLE_JIT, reason="this run is already without the JIT")
def test_the_kernel_unit_tests_pass_as_plain_python():
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *(str(HERE / f) for f in UNIT_FILES)]
    run = subprocess.run(cmd, env=env, cwd=HERE.parent, capture_output=True, text=True, timeout=1200)
    tail = run.stdout[-4000:] + run.stderr[-2000:]
    assert run.returncode == 0, f"with NUMBA_DISABLE_JIT=1:\n{tail}"
    summary = run.stdout.strip().splitlines()[-1]
    assert " passed" in summary and "failed" not in summary and "error" not in summary, summary
    assert int(summary.split(" passed")[0].split()[-1]) >= 30, summary  # the files' tests ran, not a few
