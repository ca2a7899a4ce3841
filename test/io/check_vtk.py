#!/usr/bin/python3
"""Read a ParaView file written by ancfdae back with the VTK library itself and check it.

  check_vtk.py FILE.vtu POINTS CELLS UX UY UZ TOL [ARRAY] [--rigid N] [--bodies N]

POINTS, CELLS: expected counts. UX UY UZ: expected mean of the named point array (default
"displacement") over the far face (points 4..7) of the last beam cell, i.e. the section corners
at the end of the last element, whose mean is that node's value; TOL: absolute tolerance [m].
--rigid N: N cells with element_id -1 (rigid bodies' boxes); --bodies N: N distinct body_id.
Every cell must be a hexahedron; the cell arrays von_mises, body_id and element_id must exist.
Exit 0 when all hold.
"""
import sys

import vtk


def main(argv):
    options = {}
    args = []
    i = 1
    while i < len(argv):
        if argv[i].startswith("--"):
            options[argv[i][2:]] = int(argv[i + 1])
            i += 2
        else:
            args.append(argv[i])
            i += 1
    path, points, cells = args[0], int(args[1]), int(args[2])
    expected = [float(x) for x in args[3:6]]
    tol = float(args[6])
    name = args[7] if len(args) > 7 else "displacement"
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    errors = []
    if grid.GetNumberOfPoints() != points:
        errors.append(f"points {grid.GetNumberOfPoints()} != {points}")
    if grid.GetNumberOfCells() != cells:
        errors.append(f"cells {grid.GetNumberOfCells()} != {cells}")
    for c in range(grid.GetNumberOfCells()):
        if grid.GetCellType(c) != vtk.VTK_HEXAHEDRON:
            errors.append(f"cell {c} of type {grid.GetCellType(c)} is not a hexahedron")
            break
    arrays = {n: grid.GetCellData().GetArray(n) for n in ("von_mises", "body_id", "element_id")}
    for n, a in arrays.items():
        if a is None:
            errors.append(f"no cell array {n}")
    array = grid.GetPointData().GetArray(name)
    if array is None:
        errors.append(f"no point array {name}")
    elif arrays["element_id"] is not None:
        element = arrays["element_id"]
        beam = [c for c in range(grid.GetNumberOfCells()) if element.GetTuple1(c) >= 0]
        if beam:
            ids = grid.GetCell(beam[-1]).GetPointIds()
            face = [ids.GetId(k) for k in range(4, 8)]
            mean = [sum(array.GetTuple3(p)[i] for p in face) / 4 for i in range(3)]
            if any(abs(m - e) > tol for m, e in zip(mean, expected)):
                errors.append(f"{name} at the end of the last element {mean} != {expected} (tolerance {tol})")
        rigid = grid.GetNumberOfCells() - len(beam)
        if "rigid" in options and rigid != options["rigid"]:
            errors.append(f"rigid-body cells {rigid} != {options['rigid']}")
    if "bodies" in options and arrays["body_id"] is not None:
        bodies = {int(arrays["body_id"].GetTuple1(c)) for c in range(grid.GetNumberOfCells())}
        if len(bodies) != options["bodies"]:
            errors.append(f"bodies {sorted(bodies)}: expected {options['bodies']}")
    for e in errors:
        print(f"check_vtk: {path}: {e}", file=sys.stderr)
    print(f"check_vtk: {path}: {'ok' if not errors else 'FAILED'}")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
