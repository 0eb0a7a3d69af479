"""The particle series opens as a time series with the point arrays of the output contract:
in ParaView itself (pvpython, Debian package ``paraview``; skipped where it is absent) and,
always, in pure Python (meshio's XDMF time-series reader, h5py, meshio for the VTU files)."""
import json
import shutil
import subprocess
import sys

import numpy as np
import pytest
import yaml

from conftest import ROOT, tank_case
from output_checks import POINT_ARRAYS, pvd_frames, xdmf_frames

PVPYTHON = shutil.which("pvpython")
COMPONENTS = {"pressure": 1, "velocity": 3, "density": 1, "kind": 1, "free_surface": 1}


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("pv")
    data = tank_case(d0=0.04, end=0.03)
    data["output"] = {"interval": 0.01, "format": "both"}
    f = tmp / "tank.yaml"
    f.write_text(yaml.safe_dump(data))
    r = subprocess.run([sys.executable, "-m", "ispher", "run", str(f), "--out", str(tmp / "out"), "--quiet"],
                       capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    return tmp / "out"


@pytest.mark.skipif(PVPYTHON is None, reason="pvpython not found: install the Debian package 'paraview' "
                                             "to open the series in ParaView itself")
def test_paraview_opens_the_xdmf_and_pvd_series(run_dir):
    xdmf, pvd = run_dir / "particles.xdmf", run_dir / "particles.pvd"
    r = subprocess.run([PVPYTHON, str(ROOT / "tools" / "paraview_inspect.py"), str(xdmf), str(pvd)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    seen = json.loads(r.stdout.strip().splitlines()[-1])
    frames = xdmf_frames(xdmf)
    times = [t for t, _ in frames]
    assert len(times) == 4  # t = 0 and every 0.01 s to 0.03 s
    for path, reader in ((xdmf, "Xdmf3ReaderS"), (pvd, "PVDReader")):
        info = seen[str(path)]
        assert info["reader"] == reader
        np.testing.assert_allclose(info["times"], times, rtol=1e-12)
        for step, (_, arrays) in zip(info["steps"], frames):
            assert step["points"] == arrays["points"].shape[0]
            for name, ncomp in COMPONENTS.items():
                assert step["arrays"][name]["components"] == ncomp, (path, name)
            lo, hi = step["arrays"]["pressure"]["range"]
            assert lo == pytest.approx(arrays["pressure"].min()) and hi == pytest.approx(arrays["pressure"].max())
            assert step["arrays"]["kind"]["range"] == [0.0, 2.0]  # fluid, wall and dummy particles


def test_python_readers_open_the_xdmf_and_pvd_series(run_dir):
    import meshio

    frames = xdmf_frames(run_dir / "particles.xdmf")  # every h5 reference resolves
    with meshio.xdmf.TimeSeriesReader(run_dir / "particles.xdmf") as reader:
        points, _ = reader.read_points_cells()
        assert reader.num_steps == len(frames) == 4
        np.testing.assert_array_equal(points, frames[0][1]["points"])
        for k, (t, arrays) in enumerate(frames):
            t_m, point_data, _ = reader.read_data(k)
            assert t_m == t and set(POINT_ARRAYS) <= set(point_data)
            for name in POINT_ARRAYS:
                np.testing.assert_array_equal(point_data[name], arrays[name])
            assert point_data["velocity"].shape[1] == 3 and set(np.unique(point_data["kind"])) == {0, 1, 2}
    vtu = pvd_frames(run_dir / "particles.pvd")
    assert [t for t, _ in vtu] == pytest.approx([t for t, _ in frames], rel=1e-12)
    for (_, mesh), (_, arrays) in zip(vtu, frames):
        np.testing.assert_allclose(mesh.points, arrays["points"])
        for name in POINT_ARRAYS:
            np.testing.assert_allclose(mesh.point_data[name].reshape(arrays[name].shape), arrays[name])
