"""Checkpoints: the whole state of a run in one ``.npz``, written atomically (temp file + rename).

A checkpoint holds the particle arrays, the run's clock (t, Δt, step count, next
output time), the step's own state (which particles have crossed a wall, the
boundary volumes) and the sampled probe and diagnostic series, so that a resumed
run continues exactly where the interrupted one stood. Only committed states are
saved: the run writes checkpoints between steps.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

FORMAT = 1
PARTICLE_FIELDS = ("x", "u", "p", "rho", "mass", "kind", "id", "free_surface", "wall_of", "wall_normal")


def save_checkpoint(path: str | os.PathLike, *, particles, clock: dict, stepper_state: dict, series: dict,
                    diag: dict) -> None:
    path = Path(path)
    arrays = {f"particles.{k}": getattr(particles, k) for k in PARTICLE_FIELDS}
    arrays.update({f"clock.{k}": np.asarray(v) for k, v in clock.items()})
    arrays.update({f"stepper.{k}": np.asarray(v) for k, v in stepper_state.items()})
    arrays.update({f"series.{k}": np.asarray(v, float) for k, v in series.items()})
    arrays.update({f"diag.{k}": np.asarray(v, float) for k, v in diag.items()})
    arrays["format"] = np.asarray(FORMAT)
    arrays["particles.n_fluid"] = np.asarray(particles.n_fluid)
    arrays["particles.n_wall"] = np.asarray(particles.n_wall)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **arrays)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def load_checkpoint(path: str | os.PathLike) -> dict:
    """``{"particles": {...}, "clock": {...}, "stepper": {...}, "series": {...}, "diag": {...}}``."""
    with np.load(path) as z:
        if int(z["format"]) != FORMAT:
            raise ValueError(f"{path}: checkpoint format {int(z['format'])}, this ispher reads {FORMAT}")
        out = {"particles": {}, "clock": {}, "stepper": {}, "series": {}, "diag": {}}
        for key in z.files:
            if key == "format":
                continue
            group, name = key.split(".", 1)
            out[group][name] = z[key]
    return out
