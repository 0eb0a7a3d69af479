"""The speed-accuracy trade of the Hu & Kashiwagi dam break: `ispher study` runs, a markdown table in docs/tradeoff.md.

Three studies against the experiment's first peak at A (1576.9 Pa at 0.348 s):

1. resolution x Courant number: ``--vary particles.spacing=... --vary time.cfl=...`` at the
   case's PPE tolerance;
2. finer spacings (``--fine-spacing``, 0.004 and 0.002 m), each its own study at its
   ``--fine-cfls`` (the most expensive studies: D0 = 0.002 m leaves out C = 0.05, about
   25 min alone on one core);
3. PPE tolerance: ``--vary ppe.tol=...`` at one spacing and the case's Courant number.

Each runs to ``--end`` (default 0.45 s: past the first impact) with no particle output,
and is measured twice: on the raw probe series and after a ``--smooth`` running mean
(2 ms; the second pass reuses every run; ``--keep-failed``: a member a guard stopped is not
run again on a re-run of the tool).
Members already complete are skipped (re-running continues a stopped study). The
markdown (tables, Pareto fronts, failures with their guard messages, the PNGs copied to
docs/img/) goes to ``--doc`` between the lines ``<!-- study:begin -->`` and
``<!-- study:end -->`` (tools/doc_sections.py); the hand-written text around them is kept.

    NUMBA_NUM_THREADS=1 python tools/study_dam_break.py --jobs 1
"""
from __future__ import annotations

import argparse
import csv
import os
import shutil
import subprocess
import sys
from pathlib import Path

from doc_sections import markdown_table, replace_section  # tools/ is on the path

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "dam_break_hu_kashiwagi.yaml"
REFERENCE = "A:peak=1576.9@0.348"


def run_study(out: Path, varies: list[str], sets: list[str], jobs: int, smooth: str | None,
              keep_failed: bool = False) -> tuple[list[dict], str]:
    """One ``ispher study``; its study.csv rows and the command (as a user would type it)."""
    shown = out.relative_to(ROOT) if out.is_relative_to(ROOT) else out
    cmd = [sys.executable, "-m", "ispher", "study", str(CASE.relative_to(ROOT)), "--reference", REFERENCE,
           *(["--smooth", smooth] if smooth else []), *(["--keep-failed"] if keep_failed else []),
           "--out", str(shown), "--jobs", str(jobs), "--quiet"]
    cmd += [a for v in varies for a in ("--vary", v)] + [a for s in sets for a in ("--set", s)]
    env = {**os.environ, "PYTHONPATH": str(ROOT), "NUMBA_NUM_THREADS": "1"}
    print("$", " ".join(cmd[1:]), flush=True)
    r = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    print(r.stdout, r.stderr, sep="\n", flush=True)
    if r.returncode not in (0, 1):  # 1: some member failed (recorded in the table)
        raise SystemExit(f"ispher study exited {r.returncode}")
    with open(out / "study.csv", newline="") as f:
        return list(csv.DictReader(f)), "python -m ispher " + " ".join(cmd[3:])


def _f(text: str, fmt: str) -> str:
    return format(float(text), fmt) if text not in ("", None) else "–"


def _measured(r: dict) -> list[str]:
    ok = r["status"] == "ok" and r["error"] != ""
    front = "**yes**" if r["pareto"] == "1" else ("no" if r["pareto"] == "0" else "–")
    return [_f(r["A_peak"], ".0f"), f"{100 * float(r['peak_error']):+.0f} %" if ok else "–",
            f"{1000 * float(r['t_peak_error']):+.0f}" if ok else "–", _f(r["error"], ".3f"), front]


def study_table(raw: list[dict], smooth: list[dict], keys: list[str], width: str) -> str:
    measured = ["A peak (Pa)", "peak error", "t error (ms)", "combined", "front"]
    head = [*keys, "status", "wall (s)", "steps", *(f"raw: {m}" for m in measured),
            *(f"{width}: {m}" for m in measured)]
    cells = [[*(r[k] for k in keys), r["status"], _f(r["wall_time_s"], ".1f"), r["n_steps"] or "–",
              *_measured(r), *_measured(m)] for r, m in zip(raw, smooth)]
    return markdown_table(head, cells)


def _front(rows: list[dict], keys: list[str]) -> str:
    front = sorted((r for r in rows if r["pareto"] == "1"), key=lambda r: float(r["wall_time_s"]))
    return ", ".join(" ".join(f"{k.rsplit('.', 1)[-1]}={r[k]}" for k in keys) for r in front) or "none"


def section(title: str, out: Path, varies: list[str], sets: list[str], keys: list[str], args, img: str) -> str:
    """The study run raw and again (every member reused) with the running mean: one table, two plots."""
    raw, raw_cmd = run_study(out, varies, sets, args.jobs, None, keep_failed=True)
    shutil.copyfile(out / "study.png", ROOT / "docs" / "img" / f"{img}.png")
    smooth, smooth_cmd = run_study(out, varies, sets, args.jobs, args.smooth, keep_failed=True)
    shutil.copyfile(out / "study.png", ROOT / "docs" / "img" / f"{img}_smooth.png")
    width = f"{1000 * float(args.smooth):g} ms mean"
    text = [f"### {title}", "", "```bash", raw_cmd, smooth_cmd + "   # the same runs, measured after the mean", "```",
            "", study_table(raw, smooth, keys, width), "",
            f"Pareto front (fastest first), raw: {_front(raw, keys)}; {width}: {_front(smooth, keys)}.", ""]
    failed = [r for r in raw if r["status"] != "ok"]
    if failed:
        text += ["Failed members (the guard's message, from summary.json):", ""]
        text += [f"- `{r['member']}`: {r['reason']}" for r in failed]
        text.append("")
    text += [f"![{title}, raw](img/{img}.png) ![{title}, {width}](img/{img}_smooth.png)", ""]
    return "\n".join(text)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacings", default="0.01,0.008,0.006")
    ap.add_argument("--cfls", default="0.05,0.1,0.2,0.4")
    ap.add_argument("--tols", default="1e-4,1e-6,1e-8,1e-10")
    ap.add_argument("--tol-spacing", default="0.01")
    ap.add_argument("--fine-spacing", default="0.004,0.002",
                    help="finer spacings, comma-separated, each its own study ('' skips them)")
    ap.add_argument("--fine-cfls", default="0.05,0.1,0.2,0.4;0.1,0.2,0.4",
                    help="the Courant numbers of each finer spacing, ';' between spacings (the last repeats)")
    ap.add_argument("--end", default="0.45")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "study_dam_break")
    ap.add_argument("--doc", type=Path, default=ROOT / "docs" / "tradeoff.md")
    ap.add_argument("--smooth", default="0.002", help="running-mean width (s) of the second measurement")
    args = ap.parse_args(argv)
    base = [f"time.end={args.end}", "output.format=none"]
    (ROOT / "docs" / "img").mkdir(parents=True, exist_ok=True)
    keys = ["particles.spacing", "time.cfl"]
    sections = [
        f"Generated by `NUMBA_NUM_THREADS=1 python tools/study_dam_break.py` (reference `{REFERENCE}`, the "
        f"experiment's first peak at A; every run to t = {args.end} s, no particle output; each study measured "
        f"on the raw probe series and again after a {1000 * float(args.smooth):g} ms running mean).", "",
        section("Resolution and Courant number", args.out / "resolution_courant",
                [f"particles.spacing={args.spacings}", f"time.cfl={args.cfls}"], base, keys, args,
                "tradeoff_resolution_courant")]
    fine = [s.strip() for s in args.fine_spacing.split(",") if s.strip()]
    fine_cfls = [c.strip() for c in args.fine_cfls.split(";")]
    for i, spacing in enumerate(fine):
        cfls = fine_cfls[min(i, len(fine_cfls) - 1)]
        suffix = "" if i == 0 else f"_{i + 1}"
        sections.append(section(f"Finer: D0 = {spacing} m (a separate study: the product above would "
                                "repeat its members)",
                                args.out / f"fine{suffix}", [f"time.cfl={cfls}"],
                                [*base, f"particles.spacing={spacing}"], ["time.cfl"], args,
                                f"tradeoff_fine{suffix}"))
    sections.append(section(f"PPE tolerance (D0 = {args.tol_spacing} m)", args.out / "tolerance",
                            [f"ppe.tol={args.tols}"], [*base, f"particles.spacing={args.tol_spacing}"], ["ppe.tol"],
                            args, "tradeoff_tolerance"))
    generated = "\n".join(sections)
    replace_section(args.doc, "study", generated, title="# Speed-accuracy trade: Hu & Kashiwagi dam break")
    print(f"wrote {args.doc}")


if __name__ == "__main__":
    main()
