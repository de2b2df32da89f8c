#!/usr/bin/env python3
"""Check a VTKHDF UnstructuredGrid file the way ParaView will see it.

Usage: check_vtkhdf.py FILE NCELLS FIELD EXPECTED... [--volume V]

Reads FILE twice: with h5py (the raw layout: attributes, dataset shapes, offsets,
cell types) and with VTK's own vtkHDFReader (what ParaView uses). Checks that there
are NCELLS hexahedra, that cell array FIELD equals EXPECTED exactly (values are given
in Python's round-trip float syntax), and, with --volume, that the cells' volumes are
positive and add up to V. Exits non-zero with a message on the first failure.
Called from tests/suite/io_vtkhdf.rs; needs numpy, h5py and vtk (scripts/setup.sh).
"""
import sys

import h5py
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

VTK_HEXAHEDRON = 12


def fail(msg):
    print(f"check_vtkhdf: FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def check_layout(path, ncells, field, expected):
    with h5py.File(path, "r") as f:
        if "VTKHDF" not in f:
            fail("no /VTKHDF group")
        g = f["VTKHDF"]
        version = list(g.attrs["Version"])
        if version[0] != 2:
            fail(f"Version {version}, expected major 2")
        type_attr = g.attrs.get_id("Type")
        tid = type_attr.get_type()
        if not isinstance(tid, h5py.h5t.TypeStringID) or tid.is_variable_str():
            fail("Type attribute is not a fixed-length string")
        if tid.get_cset() != h5py.h5t.CSET_ASCII:
            fail("Type attribute is not ASCII")
        kind = g.attrs["Type"]
        kind = kind.decode() if isinstance(kind, bytes) else str(kind)
        if kind != "UnstructuredGrid":
            fail(f"Type is {kind!r}")
        for name in ("NumberOfPoints", "NumberOfCells", "NumberOfConnectivityIds"):
            if g[name].shape != (1,):
                fail(f"{name} has shape {g[name].shape}, expected one piece")
        n = int(g["NumberOfCells"][0])
        npts = int(g["NumberOfPoints"][0])
        nconn = int(g["NumberOfConnectivityIds"][0])
        if n != ncells:
            fail(f"NumberOfCells {n}, expected {ncells}")
        if g["Points"].shape != (npts, 3) or g["Points"].dtype != np.float64:
            fail(f"Points {g['Points'].shape} {g['Points'].dtype}")
        if g["Connectivity"].shape != (nconn,):
            fail("Connectivity length")
        offsets = g["Offsets"][()]
        if offsets.shape != (n + 1,) or offsets[0] != 0 or offsets[-1] != nconn:
            fail(f"Offsets {offsets}")
        if not np.all(np.diff(offsets) == 8):
            fail("a cell does not have 8 points")
        types = g["Types"][()]
        if types.dtype != np.uint8 or not np.all(types == VTK_HEXAHEDRON):
            fail(f"Types {types.dtype} {types}")
        cd = g["CellData"]
        for name in ("level", "rank", field):
            if name not in cd or cd[name].shape != (n,):
                fail(f"CellData/{name} missing or wrong length")
        if not np.array_equal(cd[field][()], expected):
            fail(f"h5py: CellData/{field} = {cd[field][()]}, expected {expected}")


def check_vtk(path, ncells, field, expected, volume):
    reader = vtk.vtkHDFReader()
    if not reader.CanReadFile(path):
        fail("vtkHDFReader cannot read the file")
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    if not isinstance(grid, vtk.vtkUnstructuredGrid):
        fail(f"reader produced {type(grid).__name__}")
    if grid.GetNumberOfCells() != ncells:
        fail(f"VTK sees {grid.GetNumberOfCells()} cells, expected {ncells}")
    for c in range(ncells):
        if grid.GetCellType(c) != VTK_HEXAHEDRON:
            fail(f"cell {c} has VTK type {grid.GetCellType(c)}")
    arr = grid.GetCellData().GetArray(field)
    if arr is None:
        fail(f"VTK sees no cell array {field!r}")
    got = vtk_to_numpy(arr)
    if not np.array_equal(got, expected):
        fail(f"VTK: {field} = {got}, expected {expected}")
    for name in ("level", "rank"):
        if grid.GetCellData().GetArray(name) is None:
            fail(f"VTK sees no cell array {name!r}")
    if volume is not None:
        sizes = vtk.vtkCellSizeFilter()
        sizes.SetInputData(grid)
        sizes.SetComputeVolume(True)
        sizes.Update()
        vols = vtk_to_numpy(sizes.GetOutput().GetCellData().GetArray("Volume"))
        if not np.all(vols > 0):
            fail(f"non-positive cell volumes (wrong point order?): {vols}")
        if not np.isclose(vols.sum(), volume, rtol=1e-12, atol=0):
            fail(f"total volume {vols.sum()}, expected {volume}")


def main(argv):
    volume = None
    if "--volume" in argv:
        i = argv.index("--volume")
        volume = float(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    path, ncells, field = argv[0], int(argv[1]), argv[2]
    expected = np.array([float(x) for x in argv[3:]], dtype=np.float64)
    if len(expected) != ncells:
        fail(f"{len(expected)} expected values for {ncells} cells")
    check_layout(path, ncells, field, expected)
    check_vtk(path, ncells, field, expected, volume)
    print(f"check_vtkhdf: OK: {path}: {ncells} hexahedra, {field} matches (h5py and vtkHDFReader)")


if __name__ == "__main__":
    main(sys.argv[1:])
