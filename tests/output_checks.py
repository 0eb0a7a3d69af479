"""Readers that check a run directory is intact: every file parses, every reference resolves.

Shared by the guard, kill -9, resume and ParaView tests.
"""
import json
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np

from ispher.io import read_probes_csv

POINT_ARRAYS = ("pressure", "velocity", "density", "kind", "free_surface")


def xdmf_frames(path):
    """``[(t, {"points": array, name: array, ...}), ...]`` of an XDMF series; every DataItem is
    opened in its h5 file and its shape checked against the XDMF ``Dimensions``."""
    path = Path(path)
    root = ET.parse(path).getroot()  # raises on a truncated or malformed index
    collection = root.find("Domain/Grid")
    assert collection.get("CollectionType") == "Temporal"
    frames = []
    files = {}
    try:
        for grid in collection.findall("Grid"):
            t = float(grid.find("Time").get("Value"))
            arrays = {}
            for parent in grid:
                item = parent.find("DataItem")
                if item is None:
                    continue
                fname, _, dset = item.text.strip().partition(":")
                if fname not in files:
                    files[fname] = h5py.File(path.parent / fname, "r")
                data = files[fname][dset][()]
                dims = tuple(int(d) for d in item.get("Dimensions").split())
                assert data.shape == dims, (item.text, data.shape, dims)
                name = "points" if parent.tag == "Geometry" else parent.get("Name", parent.tag)
                arrays[name] = data
            frames.append((t, arrays))
    finally:
        for f in files.values():
            f.close()
    return frames


def pvd_frames(path):
    """``[(t, meshio.Mesh), ...]`` of a PVD series, each ``.vtu`` read with meshio."""
    import meshio

    path = Path(path)
    root = ET.parse(path).getroot()
    return [(float(ds.get("timestep")), meshio.read(path.parent / ds.get("file")))
            for ds in root.iter("DataSet")]


def probes_rows(path):
    """The columns of a probes/diagnostics CSV; asserts every line below the header parses."""
    path = Path(path)
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    for line in lines[1:]:
        fields = line.split(",")
        assert len(fields) == len(header), line
        [float(v) for v in fields]
    return read_probes_csv(path)


def summary(out):
    return json.loads((Path(out) / "summary.json").read_text())


def assert_last_good_state_saved(out, *, t_end, n_steps):
    """The output of a run that stopped at ``t_end`` holds its last good state, readable."""
    out = Path(out)
    probes = probes_rows(out / "probes.csv")
    assert probes["t"][-1] == t_end and probes["t"].size == n_steps + 1
    assert all(np.isfinite(v).all() for v in probes.values())
    diag = probes_rows(out / "diagnostics.csv")
    assert diag["t"].size == n_steps
    frames = xdmf_frames(out / "particles.xdmf")
    times = [t for t, _ in frames]
    assert times == sorted(set(times)) and times[-1] == t_end
    last = frames[-1][1]
    assert set(POINT_ARRAYS) <= set(last)
    assert all(np.isfinite(a).all() for a in last.values())
    return frames
