"""The run: time, adaptive Δt, output schedule, probes, guards and the files of DESIGN.md.

State (:class:`ispher.particles.Particles`), the step (:class:`ispher.step.ISPHStep`)
and the run (:class:`Simulation`) are separate: the step does no I/O; the run
owns the clock and the output directory.

Time step (thesis eq. 3.17-3.20): ``dt_lim = min(C D0 / V_max, 0.1 D0^2 / nu)``;
after each step the next one is ``0.9 dt`` if the step exceeded the limit, else
``1.1 dt``, never above ``time.dt_max`` (``auto``: ``C D0 / sqrt(g H)``, H the
tallest fluid block, so a fluid at rest still steps at the speed of its gravity
waves).
"""
from __future__ import annotations

import datetime as _dt
import math
import os
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import __version__

CHECKPOINT_NAME = "checkpoint.npz"
#: the dt_collapse guard fires below this fraction of time.dt_max
DT_COLLAPSE = 1e-6


@dataclass
class RunResult:
    status: str
    reason: str | None
    summary: dict
    out_dir: Path | None


def git_revision() -> str | None:
    try:
        here = Path(__file__).resolve().parent
        out = subprocess.run(["git", "-C", str(here), "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, timeout=5)
        return out.stdout.strip() or None
    except (OSError, subprocess.SubprocessError):
        return None


class Progress:
    """One status line on a terminal (rewritten in place); a line per 10 % otherwise; nothing when quiet."""

    def __init__(self, t_end: float, *, enabled: bool, stream=sys.stderr):
        self.t_end = t_end
        self.stream = stream
        self.tty = enabled and stream.isatty()
        # on a terminal: one line rewritten in place; in a log file: a line per 10 %; in CI: nothing
        self.enabled = enabled and (self.tty or not os.environ.get("CI"))
        self._last = 0.0
        self._next_fraction = 0.1
        self.start(0.0, 0)

    def start(self, t: float, step: int) -> None:
        """Rates and ETA count from here (a resumed run: from the checkpoint, not from t = 0)."""
        self._t0 = time.perf_counter()
        self._t_start, self._step_start = t, step

    def update(self, *, t, dt, step, iters):
        if not self.enabled:
            return
        now = time.perf_counter()
        frac = t / self.t_end
        if self.tty and now - self._last < 0.25 and frac < 1.0:
            return
        if not self.tty and frac < self._next_fraction:
            return
        self._last = now
        wall = now - self._t0
        rate = (t - self._t_start) / wall if wall > 0 else 0.0
        eta = (self.t_end - t) / rate if rate > 0 else float("inf")
        steps = (step - self._step_start) / wall if wall > 0 else 0.0
        line = (f"t = {t:.4f} / {self.t_end:g} s  ({100 * frac:5.1f} %)  dt = {dt:.2e} s  step {step}  "
                f"PPE {iters} it  {steps:.1f} steps/s  ETA {eta:.0f} s")
        if self.tty:
            self.stream.write("\r" + line + "   ")
        else:
            self.stream.write(line + "\n")
            while self._next_fraction <= frac:
                self._next_fraction += 0.1
        self.stream.flush()

    def close(self):
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


class Simulation:
    """Build the scene of a case and run it to ``time.end``, writing into ``out_dir`` (None: no files)."""

    def __init__(self, case, *, out_dir: str | os.PathLike | None = None, progress: bool = True,
                 command: str | None = None, checkpoint_every: float | None = None, resume: bool = False):
        from .geometry.build import build
        from .step import ISPHStep

        self.case = case
        self.out_dir = Path(out_dir) if out_dir is not None else None
        self.command = command
        t0 = time.perf_counter()
        self.particles, self.scene = build(case)
        self.stepper = ISPHStep(case, self.particles, self.scene)
        self.build_s = time.perf_counter() - t0
        self.progress = Progress(case.time.end, enabled=progress)
        d0 = case.particles.spacing
        g = case.fluid.gravity_scale
        self.cfl = case.time.cfl
        self.dt_max = (self.cfl * d0 / math.sqrt(g * self.scene.fluid_height)
                       if case.time.dt_max == "auto" else float(case.time.dt_max))
        self.dt = 0.1 * self.dt_max if case.time.dt_initial == "auto" else float(case.time.dt_initial)
        #: the laminar viscosity the step applies (none with physics.viscosity: none, so no limit from it)
        self.nu = self.stepper.nu if self.stepper.viscous else 0.0
        self.dt_viscous = 0.1 * d0 * d0 / self.nu if self.nu > 0 else math.inf
        self.t = 0.0
        self.n_steps = 0
        self.probe_names = [p.name for p in case.probes]
        self.series = {"t": [], **{n: [] for n in self.probe_names}}
        self.diag_names = ["dt", "E_den", "E_div", "ppe_iterations", "ppe_residual", "n_free_surface", "v_max",
                           "wall_crossings", "wall_contacts"]
        self.diag = {k: [] for k in self.diag_names}
        self.output_s = 0.0
        self.probe_s = 0.0
        self.next_output = 0.0
        self.checkpoint_every = checkpoint_every
        self.next_checkpoint = checkpoint_every if checkpoint_every else math.inf
        self.resumed_from = None
        self._stop_requested = False
        self._warned_crossing = False
        self._warned_removed = False
        self._warned_stroke = False
        self._frame_t = None  # time of the last particle frame written
        self.checkpoint_t = None  # time of the checkpoint in out_dir, if any
        if resume:
            self._restore(self.out_dir / CHECKPOINT_NAME)

    # -- checkpoints -----------------------------------------------------------
    def save_checkpoint(self):
        from .checkpoint import save_checkpoint

        save_checkpoint(self.out_dir / CHECKPOINT_NAME, particles=self.particles,
                        clock={"t": self.t, "dt": self.dt, "n_steps": self.n_steps, "next_output": self.next_output,
                               "checkpoint_every": self.checkpoint_every or 0.0},
                        stepper_state={"crossed": self.stepper.crossed, "volume0": self.stepper.volume0,
                                       "wall_contacts": self.stepper.wall_contacts,
                                       **self.stepper.resume_state()},
                        series=self.series, diag=self.diag)
        self.checkpoint_t = self.t

    def _restore(self, path):
        from .checkpoint import load_checkpoint

        if not path.exists():
            raise FileNotFoundError(f"{path}: no checkpoint to resume from (run with --checkpoint-every)")
        ck = load_checkpoint(path)
        P = self.particles
        if int(ck["particles"]["n_fluid"]) != P.n_fluid or int(ck["particles"]["n_wall"]) != P.n_wall:
            raise ValueError(f"{path}: the checkpoint has {int(ck['particles']['n_fluid'])} fluid particles, "
                             f"the case builds {P.n_fluid}: it belongs to another case")
        from .checkpoint import PARTICLE_FIELDS

        for k in PARTICLE_FIELDS:
            getattr(P, k)[...] = ck["particles"][k]
        c = ck["clock"]
        self.t, self.dt, self.n_steps = float(c["t"]), float(c["dt"]), int(c["n_steps"])
        self.next_output = float(c["next_output"])
        if not self.checkpoint_every and float(c.get("checkpoint_every", 0.0)) > 0.0:
            # a resumed run keeps checkpointing as the interrupted one did (--checkpoint-every overrides)
            self.checkpoint_every = float(c["checkpoint_every"])
        self.stepper.crossed[...] = ck["stepper"]["crossed"]
        self.stepper.volume0[...] = ck["stepper"]["volume0"]
        self.stepper.wall_contacts = int(ck["stepper"].get("wall_contacts", 0))
        if "x_ref" in ck["stepper"]:  # absent from checkpoints of earlier versions
            self.stepper.restore_resume_state(ck["stepper"])
        self.series = {k: list(ck["series"][k]) for k in self.series}
        self.diag = {k: list(ck["diag"][k]) for k in self.diag}
        if self.checkpoint_every:
            self.next_checkpoint = (math.floor(self.t / self.checkpoint_every + 1e-9) + 1) * self.checkpoint_every
        self.resumed_from = self.t
        self.checkpoint_t = self.t

    # -- sampling ------------------------------------------------------------
    def probe_values(self):
        return [pr.sample(self.particles) for pr in self.scene.probes]

    def point_data(self):
        P = self.particles
        data = {"pressure": P.p, "velocity": P.u, "density": P.rho, "kind": P.kind.astype(np.int32),
                "free_surface": P.free_surface.astype(np.int32), "id": P.id, **self.error_fields()}
        porous = self.stepper.porous
        if porous is not None:  # porosity n of where each particle is (dummies: their wall particle's)
            n_centre = porous.state(P.x, P.u, P.n_fluid, P.n_centre, 0.0)[0]
            data["porosity"] = np.concatenate([n_centre, n_centre[P.wall_of[P.n_centre - P.n_fluid:]]])
            data["interface_zone"] = np.concatenate([porous.interface_zone(P.x, P.n_centre),
                                                     np.zeros(P.n - P.n_centre, bool)]).astype(np.int32)
        return data

    def error_fields(self):
        """Where the errors of E_den and E_div sit (thesis 5.5.2): per particle
        ``density_error = (rho - rho0) / rho0`` (summation density) and ``divergence`` = div u
        (1/s), by the operators of the after-correction diagnostics; 0 on dummy particles."""
        from .engine.operators import density_divergence_and_wall_side

        P, st = self.particles, self.stepper
        nc = P.n_centre
        offsets, indices = st._list_for(P.x)
        rho, div, _ = density_divergence_and_wall_side(P.x, P.u, st.mixture_mass(P.x), P.n_fluid, nc, offsets, indices, st.h,
                                                       st.norm, P.wall_of, P.wall_normal, st.wall_normal2)
        density_error = np.zeros(P.n)
        divergence = np.zeros(P.n)
        density_error[:nc] = (rho - st.rho0) / st.rho0
        divergence[:nc] = div
        return {"density_error": density_error, "divergence": divergence}

    def write_frame(self, writers):
        t0 = time.perf_counter()
        for w in writers:
            w.write(self.t, self.particles.x, self.point_data())
        self._frame_t = self.t
        self.output_s += time.perf_counter() - t0

    # -- the run -------------------------------------------------------------
    def run(self, *, on_step=()) -> RunResult:
        """Run to ``time.end``. ``on_step`` callables get ``(simulation, report)`` after every committed step."""
        from .io import ProbeCsvWriter, build_summary, make_particle_writers, write_summary, write_text_atomic
        from .guards import SimulationFailed

        case = self.case
        wall0 = time.perf_counter()
        writers, probe_csv, diag_csv = [], None, None
        if self.out_dir is not None:
            from .case import dump_case

            self.out_dir.mkdir(parents=True, exist_ok=True)
            provenance = {"ispher_version": __version__, "git": git_revision(),
                          "date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
                          "command": self.command}
            if self.resumed_from is None:
                write_text_atomic(self.out_dir / "case.yaml", dump_case(case, extra=provenance))
            # on resume: keep what was written up to the checkpoint, drop what came after it
            keep = None if self.resumed_from is None else self.resumed_from * (1 + 1e-12) + 1e-15
            writers = make_particle_writers(case.output.format, self.out_dir, append_from=keep)
            probe_csv = ProbeCsvWriter(self.out_dir / "probes.csv", self.probe_names, resume_from=self.resumed_from)
            diag_csv = ProbeCsvWriter(self.out_dir / "diagnostics.csv", self.diag_names,
                                      resume_from=self.resumed_from)

        status, reason, guard = "ok", None, None
        previous_handler = self._install_interrupt_handler()
        try:
            if self.resumed_from is None:
                self._sample(probe_csv)
                if writers:
                    self.write_frame(writers)
                self.next_output = case.output.interval
            self.progress.start(self.t, self.n_steps)
            while self.t < case.time.end - 1e-12:
                if self._stop_requested:
                    raise KeyboardInterrupt
                dt = self._step_to_end(self.dt, case.time.end - self.t)
                if self.stepper.waves is not None:
                    self.stepper.waves.before_step(self.t, dt)  # the paddle moves to X(t + dt)
                report = self.stepper.advance(dt)
                self.t += dt
                self.n_steps += 1
                self._record_diag(diag_csv, dt, report)
                for callback in on_step:
                    callback(self, report)
                if self.n_steps % case.output.probe_every == 0:
                    self._sample(probe_csv)
                if writers and self.t >= self.next_output - 1e-12:
                    self.write_frame(writers)
                if self.t >= self.next_output - 1e-12:
                    while self.next_output <= self.t + 1e-12:
                        self.next_output += case.output.interval
                self.stepper.maybe_resort()
                self.dt = self._next_dt(dt, report.v_courant)
                if self.dt < DT_COLLAPSE * self.dt_max:
                    raise SimulationFailed(
                        "dt_collapse", f"the time step collapsed to {self.dt:.3e} s, below {DT_COLLAPSE:g} "
                        f"time.dt_max = {DT_COLLAPSE * self.dt_max:.3e} s, with a fluid speed of "
                        f"{report.v_max:.3g} m/s. Try a smaller time.cfl or ppe.alpha closer to 0, or set "
                        "guards.max_speed to the fastest physical speed of the case so that the run stops "
                        "when the flow first becomes unphysical.")
                if report.new_removed and not self._warned_removed:
                    self._warned_removed = True
                    print(f"ispher: warning: {report.new_removed} fluid particles left the domain at "
                          f"t = {self.t:.5f} s and were removed from the flow (guards.escaped: remove; "
                          "the count is summary.json particles_removed)", file=sys.stderr)
                if report.new_crossings and not self._warned_crossing:
                    self._warned_crossing = True
                    print(f"ispher: warning: {report.new_crossings} fluid particles crossed a wall at "
                          f"t = {self.t:.5f} s (guards.wall_crossing: warn; the count is summary.json "
                          "wall_crossings)", file=sys.stderr)
                waves = self.stepper.waves
                if waves is not None and waves.absorber is not None and waves.absorber.stopped_at is not None \
                        and not self._warned_stroke:
                    self._warned_stroke = True
                    print(f"ispher: warning: the absorbing wall reached its stroke, {waves.absorber.stroke:.4g} m "
                          f"(waves.absorber.stroke, or the room behind it), at t = "
                          f"{waves.absorber.stopped_at:.5f} s and stands there: it reflects like a fixed wall "
                          "while it does", file=sys.stderr)
                self.progress.update(t=self.t, dt=dt, step=self.n_steps, iters=report.ppe_iterations)
                if self.out_dir is not None and self.t >= self.next_checkpoint - 1e-12:
                    self.save_checkpoint()
                    while self.next_checkpoint <= self.t + 1e-12:
                        self.next_checkpoint += self.checkpoint_every
        except SimulationFailed as err:
            status, reason, guard = "failed", f"{err.guard}: {err} (at t = {self.t:.5f} s, step {self.n_steps + 1})", err.guard
        except KeyboardInterrupt:
            status, reason, guard = "failed", f"interrupted by the user at t = {self.t:.5f} s", "interrupted"
            if self.out_dir is not None:
                self.save_checkpoint()  # the state between two steps: resume with --resume
                reason += "; checkpoint written, continue with --resume"
        finally:
            self._restore_interrupt_handler(previous_handler)
            self.progress.close()
            if status == "failed" and guard != "interrupted" and writers and self._frame_t != self.t:
                self.write_frame(writers)  # the last good state (the failed step was never committed)
            for w in writers:
                w.close()
            for f in (probe_csv, diag_csv):
                if f is not None:
                    f.close()

        timing = dict(self.stepper.timer.seconds)
        timing.update(build=self.build_s, output=self.output_s, probes=self.probe_s)
        wall = time.perf_counter() - wall0 + self.build_s
        timing["total"] = wall
        diag_max = {f"{k}_max": (float(np.max(v)) if v else 0.0) for k, v in self.diag.items()
                    if k in ("E_den", "E_div")}
        iters = np.asarray(self.diag["ppe_iterations"]) if self.diag["ppe_iterations"] else np.zeros(1)
        dts = np.asarray(self.diag["dt"]) if self.diag["dt"] else np.zeros(1)
        P = self.particles
        from .case.inert import inert_options

        summary = build_summary(
            status=status, reason=reason, n_fluid=P.n_fluid, n_boundary=P.n_boundary, n_steps=self.n_steps,
            t_end=self.t, wall_time_s=wall, probes={k: np.asarray(v) for k, v in self.series.items()},
            diagnostics=diag_max, wall_crossings=self.stepper.wall_crossings, timing=timing,
            extra={"case": case.name, "ispher_version": __version__, "guard": guard,
                   "wall_contacts": self.stepper.wall_contacts,
                   "particles_removed": self.stepper.particles_removed,
                   "resumed_from": self.resumed_from, "checkpoint_t": self.checkpoint_t,
                   "n_wall": P.n_wall, "n_dummy": P.n - P.n_centre, "alpha": case.ppe.alpha,
                   "alpha_source": case.ppe.alpha_source,
                   "ppe_iterations_mean": float(iters.mean()), "ppe_iterations_max": int(iters.max()),
                   "dt_min": float(dts.min()), "dt_max": float(dts.max()),
                   "particle_steps_per_s": P.n_fluid * self.n_steps / wall if wall > 0 else 0.0,
                   "numba_threads": _numba_threads(), **self._absorber_summary(),
                   "warnings": [str(item) for item in inert_options(case)]})
        if self.out_dir is not None:
            write_summary(self.out_dir / "summary.json", summary)
        return RunResult(status, reason, summary, self.out_dir)

    def _install_interrupt_handler(self):
        """Ctrl-C asks the run to stop after the current step (a second Ctrl-C stops at once)."""
        import signal
        import threading

        if threading.current_thread() is not threading.main_thread():
            return None

        def handler(signum, frame):
            if self._stop_requested:
                raise KeyboardInterrupt
            self._stop_requested = True

        return signal.signal(signal.SIGINT, handler)

    @staticmethod
    def _restore_interrupt_handler(previous):
        import signal

        if previous is not None:
            signal.signal(signal.SIGINT, previous)

    #: the last steps of a run are equal, each at least (n - 1) / n of the step (n of them)
    ENDING_STEPS = 10

    @staticmethod
    def _step_to_end(dt, remaining):
        """``dt``, or when fewer than ``ENDING_STEPS`` steps remain, equal steps that land on the end
        time, each at least 0.9 ``dt``.

        A last step much shorter than the others is avoided: the density source scales as
        ``1/dt^2``, and a sliver of a step turns a round-off density error into a pressure
        kick (measured: a tank at rest got a 3x velocity jump from a 1e-6 s last step). Landing
        in two steps was not enough: two steps of 0.58 dt at the end of the porous bed at
        D0 = 0.02 m dropped the pressure probes by 180 Pa (5 %) in the last samples.
        """
        if remaining <= Simulation.ENDING_STEPS * dt:
            return remaining / math.ceil(remaining / dt - 1e-9)
        return dt

    def _next_dt(self, dt, v_max):
        """The 0.9 / 1.1 rule of thesis eq. 3.20 against the Courant and viscous limits.

        The viscous limit is ``0.1 D0^2 / (nu + nu_T)``, ``nu_T`` the largest SPS eddy viscosity
        of the last step (0 without turbulence), as PHYSICS.md asks; ``nu`` is 0 with
        ``physics.viscosity: none``.
        """
        d0 = self.case.particles.spacing
        nu_t = getattr(self.stepper, "nu_t_max", 0.0)
        viscous = self.dt_viscous if nu_t <= 0.0 else 0.1 * d0 * d0 / (self.nu + nu_t)
        limit = min(self.cfl * d0 / v_max if v_max > 0 else math.inf, viscous)
        nxt = 0.9 * dt if dt > limit else 1.1 * dt
        return min(nxt, self.dt_max)

    def _sample(self, probe_csv):
        t0 = time.perf_counter()
        values = self.probe_values()
        self.series["t"].append(self.t)
        for n, v in zip(self.probe_names, values):
            self.series[n].append(v)
        if probe_csv is not None:
            probe_csv.write_row(self.t, values)
        self.probe_s += time.perf_counter() - t0

    def _absorber_summary(self) -> dict:
        """summary.json's ``absorber``: the absorbing wall's final and largest displacement (m)."""
        waves = self.stepper.waves
        if waves is None or waves.absorber is None:
            return {}
        a = waves.absorber
        return {"absorber": {"displacement_m": a.X, "largest_displacement_m": a.X_max,
                             "velocity_m_s": a.V, "stroke_reached_at_s": a.stopped_at}}

    def _record_diag(self, diag_csv, dt, r):
        row = [dt, r.E_den, r.E_div, r.ppe_iterations, r.ppe_residual, r.n_free_surface, r.v_max,
               self.stepper.wall_crossings, r.wall_contacts]
        for k, v in zip(self.diag_names, row):
            self.diag[k].append(v)
        if diag_csv is not None:
            diag_csv.write_row(self.t, row)


def _numba_threads() -> int:
    """The numba threads the run's parallel kernels used (summary.json ``numba_threads``)."""
    import numba

    return int(numba.get_num_threads())
