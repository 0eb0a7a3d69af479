"""``ispher plot DIR`` and the probes' ``reference:`` key."""
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import yaml  # noqa: E402

from conftest import ROOT, tank_case  # noqa: E402
from ispher.case import CaseError, dump_case, load_case  # noqa: E402

REFERENCE = {"csv": "data/bottom.csv", "label": "hydrostatic",
             "points": [{"t": 0.01, "value": 3924.0, "label": "rho g H"},
                        {"t": 0.02, "value": 3900.0, "label": "experiment"},
                        {"t": 0.03, "value": 3950.0, "label": "experiment"}]}


def write_case(tmp_path, reference=REFERENCE, csv="t,value\n0.0,3924\n0.02,3924\n"):
    (tmp_path / "data").mkdir(exist_ok=True)
    (tmp_path / "data" / "bottom.csv").write_text(csv)
    data = tank_case(d0=0.04, end=0.02)
    data["probes"][0]["reference"] = reference
    f = tmp_path / "case.yaml"
    f.write_text(yaml.safe_dump(data))
    return f


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    from ispher.simulation import Simulation

    tmp = tmp_path_factory.mktemp("plot")
    case = load_case(write_case(tmp))
    assert Simulation(case, out_dir=tmp / "out", progress=False).run().status == "ok"
    return tmp / "out"


def test_plot_writes_a_png_per_probe_and_one_of_the_errors(run_dir):
    r = subprocess.run([sys.executable, "-m", "ispher", "plot", str(run_dir)], capture_output=True, text=True,
                       timeout=120, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    pngs = [run_dir / "plots" / "probe_bottom.png", run_dir / "plots" / "diagnostics.png"]
    assert r.stdout.split() == [str(p) for p in pngs]
    for p in pngs:
        img = mpimg.imread(p)
        assert img.ndim == 3 and img.shape[0] > 300 and img.shape[1] > 600
        assert img[..., :3].std() > 0.05  # something is drawn
    assert not list((run_dir / "plots").glob(".*"))  # no temporary file left


def test_reference_points_grouped_by_label_and_csv_curve(tmp_path):
    from ispher.plot import _draw_reference

    case = load_case(write_case(tmp_path))
    fig, ax = plt.subplots()
    _draw_reference(ax, case.probes[0].reference)
    lines = {line.get_label(): line for line in ax.lines}
    assert set(lines) == {"hydrostatic", "rho g H", "experiment"}
    np.testing.assert_array_equal(lines["hydrostatic"].get_xdata(), [0.0, 0.02])
    np.testing.assert_array_equal(lines["experiment"].get_ydata(), [3900.0, 3950.0])
    assert lines["experiment"].get_linestyle() == "None" and lines["experiment"].get_marker() != "None"
    plt.close(fig)


def test_reference_csv_is_relative_to_the_case_file_and_survives_the_resolved_case(tmp_path, monkeypatch):
    f = write_case(tmp_path)
    monkeypatch.chdir(ROOT)  # not the case file's directory
    case = load_case(f)
    assert case.probes[0].reference.csv == str((tmp_path / "data" / "bottom.csv").resolve())
    resolved = tmp_path / "elsewhere" / "case.yaml"
    resolved.parent.mkdir()
    resolved.write_text(dump_case(case))
    assert load_case(resolved) == case


def test_missing_reference_file_names_the_file_and_the_key(tmp_path):
    f = write_case(tmp_path, reference={"csv": "data/missing.csv"})
    with pytest.raises(CaseError) as err:
        load_case(f)
    msg = str(err.value)
    assert str(f) in msg and "probes[0].reference.csv" in msg and "missing.csv" in msg
    assert "file not found" in msg and "t,value" in msg


def test_reference_file_without_t_and_value_columns(tmp_path):
    f = write_case(tmp_path, csv="time,pressure\n0,1\n")
    with pytest.raises(CaseError) as err:
        load_case(f)
    assert "lacks the columns t and value" in str(err.value) and "probes[0].reference.csv" in str(err.value)


def test_plot_of_a_directory_that_is_not_a_run_exits_2(tmp_path):
    r = subprocess.run([sys.executable, "-m", "ispher", "plot", str(tmp_path)], capture_output=True, text=True,
                       timeout=120, cwd=ROOT)
    assert r.returncode == 2
    assert "case.yaml: not found" in r.stderr and "not the output directory of an ispher run" in r.stderr


def test_reference_csv_may_start_with_comment_lines(tmp_path):
    """A converted reference file states its source and conversion in leading '#' lines."""
    from ispher.io import read_probes_csv

    csv = "# source: somewhere\n# conversion: none\nt,value\n0.0,3924\n0.02,3900\n"
    case = load_case(write_case(tmp_path, reference={"csv": "data/bottom.csv"}, csv=csv))
    data = read_probes_csv(case.probes[0].reference.csv)
    np.testing.assert_array_equal(data["value"], [3924.0, 3900.0])


def test_plot_titles_every_probe_type(tmp_path):
    """Gauge, force, run-up and fluid-pressure probes have no wall point: their plots are titled by
    what places them (this crashed on the first gauge)."""
    from ispher.plot import plot_run
    from ispher.simulation import Simulation

    data = tank_case(d0=0.04, end=0.02, probes=[
        {"name": "bottom", "position": [0.2, 0.0]},
        {"name": "G", "type": "gauge", "x": 0.2, "datum": 0.4},
        {"name": "F", "type": "force", "wall": "tank"},
        {"name": "R", "type": "runup", "wall": "tank"},
        {"name": "P_mid", "type": "fluid_pressure", "position": [0.2, 0.2]}])
    case = load_case(_write(tmp_path, data))
    assert Simulation(case, out_dir=tmp_path / "out", progress=False).run().status == "ok"
    written = plot_run(tmp_path / "out")
    assert sorted(p.name for p in written) == sorted(
        ["probe_bottom.png", "probe_G.png", "probe_F.png", "probe_R.png", "probe_P_mid.png", "diagnostics.png"])


def _write(tmp_path, data):
    f = tmp_path / "case.yaml"
    f.write_text(yaml.safe_dump(data))
    return f
