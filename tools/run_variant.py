"""Run ispher with discretisation options of the step changed: a developer's A/B runner.

    python tools/run_variant.py NAME=VALUE [NAME=VALUE ...] -- run CASE [ispher run options]

Each NAME=VALUE sets a class attribute of ``ispher.step.ISPHStep`` (the options documented in
ispher/step.py, e.g. ``SHIFT_VELOCITY=0`` or ``SHIFT_VELOCITY_NEAR=off``) before the arguments
after ``--`` go to the ``ispher`` command line as they are. The attributes are not case keys:
the run's case.yaml does not record them, so name the output folder after the variant.
Example (docs/stability.md, "Energy"):

    python tools/run_variant.py SHIFT_VELOCITY_NEAR=off -- run cases/porous_bed_control.yaml \\
        --out out/control_voff --set time.end=7
"""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

from step_stability import set_step_attribute  # noqa: E402


def main(argv=None) -> None:
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--" not in argv:
        raise SystemExit(__doc__)
    cut = argv.index("--")
    for assignment in argv[:cut]:
        print("ISPHStep." + set_step_attribute(assignment), flush=True)
    from ispher.cli import main as ispher_main

    ispher_main(args=argv[cut + 1:], prog_name="ispher")


if __name__ == "__main__":
    main()
