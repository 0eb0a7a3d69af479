"""Command line: parse, call, report. Heavy modules are imported only inside commands.

Exit status: 0 success; 1 a run that failed (a guard fired; summary.json says why);
2 bad input (the message names the file, key, value and what is allowed); 130 interrupted
by Ctrl-C (a checkpoint was written).
"""
from __future__ import annotations

import sys
from pathlib import Path

import click

from . import __version__

EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 1, 2, 130


def _load(case_file, overrides):
    from .case import CaseError, load_case

    try:
        return load_case(case_file, overrides=list(overrides))
    except CaseError as err:
        click.echo(f"ispher: invalid case\n{err}", err=True)
        sys.exit(EXIT_BAD_INPUT)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="ispher")
def main():
    """ispher: incompressible SPH (mixed-source projection ISPH) for coastal wave impact."""


_set_option = click.option("--set", "overrides", multiple=True, metavar="KEY=VALUE",
                           help="Override a case key, dotted (repeatable): --set ppe.alpha=0.3 --set time.end=0.5")


@main.command()
@click.argument("case_file", type=click.Path(dir_okay=False, path_type=Path), required=False)
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="Output directory (default: out/<case file stem>).")
@_set_option
@click.option("--checkpoint-every", type=click.FloatRange(min=0.0, min_open=True), default=None, metavar="SECONDS",
              help="Write DIR/checkpoint.npz every SECONDS of simulated time (atomically).")
@click.option("--resume", "resume_dir", type=click.Path(file_okay=False, exists=True, path_type=Path), default=None,
              help="Continue the run in this output directory from its checkpoint (uses its case.yaml).")
@click.option("--quiet", is_flag=True, help="No progress line.")
def run(case_file, out_dir, overrides, checkpoint_every, resume_dir, quiet):
    """Run CASE_FILE and write case.yaml, probes.csv, diagnostics.csv, summary.json and particles.* into --out.

    Ctrl-C stops after the current step and writes a checkpoint; continue with --resume DIR.
    """
    if resume_dir is not None:
        if case_file is not None:
            raise click.UsageError("--resume DIR takes the case from DIR/case.yaml: give no CASE_FILE")
        case_file, out_dir = resume_dir / "case.yaml", resume_dir
    elif case_file is None:
        raise click.UsageError("give a CASE_FILE (or --resume DIR)")
    case = _load(case_file, overrides)
    out_dir = out_dir or Path("out") / case_file.stem
    from .geometry.build import GeometryError
    from .simulation import Simulation

    try:
        sim = Simulation(case, out_dir=out_dir, progress=not quiet, command="ispher " + " ".join(sys.argv[1:]),
                         checkpoint_every=checkpoint_every, resume=resume_dir is not None)
    except GeometryError as err:
        click.echo(f"ispher: invalid case\n{case_file}: {err}", err=True)
        sys.exit(EXIT_BAD_INPUT)
    except (FileNotFoundError, ValueError) as err:
        click.echo(f"ispher: cannot resume: {err}", err=True)
        sys.exit(EXIT_BAD_INPUT)
    P = sim.particles
    if not quiet:
        start = f"resuming at t = {sim.t:.4f} s; " if sim.resumed_from is not None else ""
        click.echo(f"ispher {__version__}: {case.name}: {start}{P.n_fluid} fluid, {P.n_wall} wall, "
                   f"{P.n - P.n_centre} dummy particles; alpha = {case.ppe.alpha}; output in {out_dir}", err=True)
    result = sim.run()
    s = result.summary
    if result.status != "ok":
        click.echo(f"ispher: run failed: {result.reason}\nThe last good state is the last frame of "
                   f"{out_dir}/particles.*; {out_dir}/summary.json has status 'failed'.", err=True)
        sys.exit(EXIT_INTERRUPTED if s.get("guard") == "interrupted" else EXIT_FAILED)
    probes = ", ".join(f"{k} max {v['max']:.4g} at {v['t_at_max']:.3f} s" for k, v in s["probes"].items()
                       if v["max"] is not None)
    click.echo(f"ok: {s['n_steps']} steps to t = {s['t_end']:.4f} s in {s['wall_time_s']:.1f} s wall; "
               f"E_den_max {s['E_den_max']:.4f}; wall crossings {s['wall_crossings']}"
               + (f"; {probes}" if probes else ""))


@main.command()
@click.argument("case_file", type=click.Path(dir_okay=False, path_type=Path), required=False)
@_set_option
@click.option("--schema", is_flag=True, help="Print every case key with its type, default, unit and range.")
def check(case_file, overrides, schema):
    """Validate CASE_FILE (and build its particles) without running it."""
    if schema:
        from .case import describe_schema

        click.echo(describe_schema())
        if case_file is None:
            return
    if case_file is None:
        raise click.UsageError("give a CASE_FILE (or --schema)")
    case = _load(case_file, overrides)
    from .geometry.build import GeometryError, build

    try:
        P, scene = build(case)
    except GeometryError as err:
        click.echo(f"ispher: invalid case\n{case_file}: {err}", err=True)
        sys.exit(EXIT_BAD_INPUT)
    click.echo(f"{case_file}: ok ({P.n_fluid} fluid, {P.n_wall} wall, {P.n - P.n_centre} dummy particles, "
               f"h = {scene.h:.4g} m, {len(scene.probes)} probes)")


if __name__ == "__main__":
    main()
