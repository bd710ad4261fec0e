"""Peer points for the isosurface charts (tests/charts/run.sh): skimage's
marching cubes (Lewiner) and vtkFlyingEdges3D on the same phantoms as
tests/charts/charts.c (src/alg/phantom.h: a 100 mm cube of n^3 float32
samples, spacing 100/n mm, centred on the origin; sphere f = R - |p| with
R = 0.35 n s; torus f = r - dist(p, ring), R = 0.28 n s, r = 0.1 n s; level 0),
one thread, median of warm runs.  Prints
"iso PHANTOM N PEER MS AREA_REL_ERR VOL_REL_ERR" lines; a missing package
prints "# PEER skipped: why" and the others still run.
Usage: peers.py"""
import math
import sys
import time

NS = (16, 24, 32, 48, 64, 96, 128)


def med(f, reps=7):
    f()
    ts = []
    for _ in range(reps):
        t0 = time.process_time()
        f()
        ts.append((time.process_time() - t0) * 1e3)
    ts.sort()
    return ts[len(ts) // 2]


def field(np, kind, n):
    s = 100.0 / n
    c = s * (np.arange(n) - (n - 1) / 2.0)
    x, y, z = np.meshgrid(c, c, c, indexing="ij")
    if kind == "sphere":
        R = 0.35 * n * s
        f = R - np.sqrt(x * x + y * y + z * z)
        exact = (4 * math.pi * R * R, 4.0 / 3.0 * math.pi * R ** 3)
    else:
        R, r = 0.28 * n * s, 0.1 * n * s
        f = r - np.sqrt((np.sqrt(x * x + y * y) - R) ** 2 + z * z)
        exact = (4 * math.pi ** 2 * R * r, 2 * math.pi ** 2 * R * r * r)
    return f.astype(np.float32), s, exact


def mesh_volume(np, verts, faces):
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    return abs(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def main():
    try:
        import numpy as np
    except ImportError as e:
        print("# numpy skipped: %s" % e)
        return
    try:
        from skimage import measure
    except ImportError as e:
        measure = None
        print("# skimage skipped: %s" % e)
    try:
        import vtk
        from vtk.util import numpy_support
        vtk.vtkSMPTools.Initialize(1)
    except ImportError as e:
        vtk = None
        print("# vtk skipped: %s" % e)
    for kind in ("sphere", "torus"):
        for n in NS:
            f, s, (area, vol) = field(np, kind, n)
            if measure is not None:
                out = {}

                def run_sk():
                    out["m"] = measure.marching_cubes(f, 0.0, spacing=(s, s, s))
                ms = med(run_sk)
                verts, faces = out["m"][0], out["m"][1]
                a = measure.mesh_surface_area(verts, faces)
                v = mesh_volume(np, verts, faces)
                print("iso %s %d skimage %.3f %.4e %.4e" % (kind, n, ms, abs(a - area) / area,
                                                            abs(v - vol) / vol))
            if vtk is not None:
                img = vtk.vtkImageData()
                img.SetDimensions(n, n, n)
                img.SetSpacing(s, s, s)
                flat = np.ascontiguousarray(f.transpose(2, 1, 0)).ravel()
                img.GetPointData().SetScalars(
                    numpy_support.numpy_to_vtk(flat, deep=True, array_type=vtk.VTK_FLOAT))
                fe = vtk.vtkFlyingEdges3D()
                fe.SetInputData(img)
                fe.SetValue(0, 0.0)
                fe.ComputeNormalsOn()
                fe.ComputeScalarsOff()

                def run_fe():
                    fe.Modified()
                    fe.Update()
                ms = med(run_fe)
                mp = vtk.vtkMassProperties()
                mp.SetInputData(fe.GetOutput())
                mp.Update()
                a, v = mp.GetSurfaceArea(), mp.GetVolume()
                print("iso %s %d vtk %.3f %.4e %.4e" % (kind, n, ms, abs(a - area) / area,
                                                        abs(v - vol) / vol))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
