"""Deterministic faults for the guard tests, installed in a subprocess before the CLI runs.

    python -c "import guard_patches; guard_patches.install('non_finite'); ..." run case.yaml ...

Each fault acts from a given step on, so that the run has a good state to save first.
"""
import functools
import sys

import numpy as np

FAULT_FROM_STEP = 5


def _inf_pressure():
    """A PPE solver that reports convergence but returns an infinite pressure."""
    import dataclasses

    from ispher.ppe import solver

    original = solver.PPESolver.__call__
    calls = {"n": 0}

    @functools.wraps(original)
    def call(self, A, b, x0=None, **kw):
        res = original(self, A, b, x0, **kw)
        calls["n"] += 1
        if calls["n"] > 3 * FAULT_FROM_STEP:  # up to 3 solves per step (surface clamp passes)
            p = res.p.copy()
            p[0] = np.inf
            res = dataclasses.replace(res, p=p, converged=True)
        return res

    solver.PPESolver.__call__ = call


def _runaway_velocity():
    """Steps that report an enormous speed to the time-step control, and a collapse threshold
    that the 0.9 rule reaches in a dozen steps (instead of ~130 at 1e-6)."""
    import dataclasses

    from ispher import simulation, step

    simulation.DT_COLLAPSE = 0.05
    original = step.ISPHStep.advance
    calls = {"n": 0}

    @functools.wraps(original)
    def advance(self, dt):
        report = original(self, dt)
        calls["n"] += 1
        if calls["n"] >= FAULT_FROM_STEP:
            report = dataclasses.replace(report, v_max=1e9, v_courant=1e9)
        return report

    step.ISPHStep.advance = advance


def _through_the_floor(spacing):
    """At one step, the fluid particle of the bottom row nearest the floor's centre is moved
    2 D0 down: behind the floor wall, inside the domain box, where the crossing detection (the
    real one, on the moved position) must find it."""
    from ispher.engine import operators

    original = operators.density_divergence_and_wall_side
    calls = {"n": 0}

    def side(x, u, mass, n_fluid, *args):
        if sys._getframe(1).f_code.co_name != "advance":  # the output's error fields call it too
            return original(x, u, mass, n_fluid, *args)
        calls["n"] += 1
        if calls["n"] == FAULT_FROM_STEP:
            fluid = x[:n_fluid]
            centre = np.abs(fluid[:, 0] - 0.5 * (fluid[:, 0].min() + fluid[:, 0].max()))
            k = int(np.lexsort((centre, np.round(fluid[:, 1] / spacing)))[0])
            x[k, 1] -= 2.0 * spacing
        return original(x, u, mass, n_fluid, *args)

    operators.density_divergence_and_wall_side = side


FAULTS = {"non_finite": _inf_pressure, "dt_collapse": _runaway_velocity, "wall_crossing": _through_the_floor}


def install(name, **kw):
    FAULTS[name](**kw)


def _kill_while_writing_h5(frame):
    """SIGKILL this process in the middle of writing XDMF frame ``frame``: after its group
    and first datasets are in the h5 file, before the frame is complete and the file closed."""
    import os
    import signal

    import h5py

    original = h5py.Group.create_dataset
    state = {"datasets": 0}

    def create_dataset(self, name, *args, **kw):
        out = original(self, name, *args, **kw)
        if self.name == f"/step_{frame:06d}":
            state["datasets"] += 1
            if state["datasets"] == 3:
                self.file.flush()  # the partial frame reaches the file: the worst case for a reader
                os.kill(os.getpid(), signal.SIGKILL)
        return out

    h5py.Group.create_dataset = create_dataset


FAULTS["kill_in_h5_write"] = _kill_while_writing_h5
