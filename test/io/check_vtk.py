#!/usr/bin/python3
"""Read a ParaView file written by ancfdae back with the VTK library itself and check it.

  check_vtk.py FILE.vtu POINTS CELLS UX UY UZ TOL [ARRAY]

POINTS, CELLS: expected counts. UX UY UZ: expected mean of the named point array (default
"displacement") over the last four points, i.e. the section corners at the tip of the last
element, whose mean is the tip node's value; TOL: absolute tolerance [m]. Exit 0 when all hold.
"""
import sys

import vtk


def main(argv):
    path, points, cells = argv[1], int(argv[2]), int(argv[3])
    expected = [float(x) for x in argv[4:7]]
    tol = float(argv[7])
    name = argv[8] if len(argv) > 8 else "displacement"
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    errors = []
    if grid.GetNumberOfPoints() != points:
        errors.append(f"points {grid.GetNumberOfPoints()} != {points}")
    if grid.GetNumberOfCells() != cells:
        errors.append(f"cells {grid.GetNumberOfCells()} != {cells}")
    if grid.GetNumberOfCells() and grid.GetCellType(0) != vtk.VTK_HEXAHEDRON:
        errors.append(f"cell type {grid.GetCellType(0)} is not a hexahedron")
    array = grid.GetPointData().GetArray(name)
    if array is None:
        errors.append(f"no point array {name}")
    else:
        n = grid.GetNumberOfPoints()
        mean = [sum(array.GetTuple3(n - 1 - k)[i] for k in range(4)) / 4 for i in range(3)]
        if any(abs(m - e) > tol for m, e in zip(mean, expected)):
            errors.append(f"{name} at the tip {mean} != {expected} (tolerance {tol})")
    if grid.GetCellData().GetArray("von_mises") is None:
        errors.append("no cell array von_mises")
    for e in errors:
        print(f"check_vtk: {path}: {e}", file=sys.stderr)
    print(f"check_vtk: {path}: {'ok' if not errors else 'FAILED'}")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
