"""Run by pvpython: what ParaView's own XDMF reader sees in a wetbed .xdmf file, as JSON on
stdout: per time, the point and cell counts, the bounds, and every point and cell array
with its components' ranges (tests/cli/paraview_test.py compares them with the .h5)."""
import json
import sys

from paraview.simple import XDMFReader, servermanager

reader = XDMFReader(FileNames=[sys.argv[1]])
reader.UpdatePipelineInformation()
times = reader.TimestepValues
times = list(times) if hasattr(times, "__len__") else [times]
frames = []
for t in times:
    reader.UpdatePipeline(t)
    data = servermanager.Fetch(reader)
    frame = {"time": t, "points": data.GetNumberOfPoints(), "cells": data.GetNumberOfCells(),
             "bounds": list(data.GetBounds()), "point": {}, "cell": {}}
    for kind, arrays in (("point", data.GetPointData()), ("cell", data.GetCellData())):
        for i in range(arrays.GetNumberOfArrays()):
            a = arrays.GetArray(i)
            frame[kind][a.GetName()] = [list(a.GetRange(c)) for c in range(a.GetNumberOfComponents())]
    frames.append(frame)
print(json.dumps(frames))
