"""Open an ispher particle series in ParaView and print what ParaView sees, as JSON.

    pvpython tools/paraview_inspect.py OUT/particles.xdmf [OUT/particles.pvd ...]

For each file: the reader ParaView chose, the time steps, and per time step the number of
points and, per point array, its number of components and value range. Used by
tests/test_paraview.py; handy to check a run by hand too.
"""
import json
import sys

from paraview.simple import OpenDataFile


def inspect(path):
    reader = OpenDataFile(path)
    if reader is None:
        raise SystemExit(f"{path}: ParaView has no reader for this file")
    steps = []
    for t in reader.TimestepValues:
        reader.UpdatePipeline(t)
        info = reader.GetDataInformation()
        arrays = {}
        for name in reader.PointData.keys():
            arr = reader.PointData[name]
            arrays[name] = {"components": arr.GetNumberOfComponents(),
                            "range": list(arr.GetRange(-1 if arr.GetNumberOfComponents() > 1 else 0))}
        steps.append({"t": t, "points": info.GetNumberOfPoints(), "arrays": arrays})
    return {"reader": reader.GetXMLName(), "times": list(reader.TimestepValues), "steps": steps}


if __name__ == "__main__":
    print(json.dumps({path: inspect(path) for path in sys.argv[1:]}))
