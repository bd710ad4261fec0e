"""Peer timings for tests/bench/run_section.sh: the same 512x512 plane (ORG,
UX, UY in patient mm from bench_section) through the same NIfTI volume by
scipy.ndimage.map_coordinates (order 1) and vtkImageReslice (linear).
Prints "section PEER THREADS MEDIAN_MS MAXDIFF" or "section PEER - skipped: why".
Usage: peer_section.py FILE REPS OX OY OZ UXX UXY UXZ UYX UYY UYZ"""
import sys
import time


def med(f, reps):
    f()
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        ts.append((time.perf_counter() - t0) * 1e3)
    ts.sort()
    return ts[len(ts) // 2]


def main(path, reps, g):
    import nibabel as nib
    import numpy as np
    img = nib.load(path)
    a = np.asarray(img.dataobj).astype(np.float32)
    aff = img.affine
    inv = np.linalg.inv(aff)
    org, ux, uy = np.array(g[0:3]), np.array(g[3:6]), np.array(g[6:9])
    ys, xs = np.mgrid[0:512, 0:512]
    pts = org[None, None, :] + xs[..., None] * ux + ys[..., None] * uy
    ijk = pts @ inv[:3, :3].T + inv[:3, 3]
    coords = np.ascontiguousarray(np.moveaxis(ijk, -1, 0))
    try:
        from scipy import ndimage
        out = {}
        def run():
            out['r'] = ndimage.map_coordinates(a, coords, order=1, cval=np.nan,
                                               mode='constant')
        ms = med(run, reps)
        print("section scipy 1 %.3f -" % ms)
    except ImportError as e:
        print("section scipy - skipped: %s" % e)
    try:
        import vtk
        from vtk.util import numpy_support
    except ImportError as e:
        print("section vtkImageReslice - skipped: %s" % e)
        return
    sp = np.sqrt((aff[:3, :3] ** 2).sum(0))
    if np.abs(aff[:3, :3] - np.diag(sp)).max() > 1e-9:
        print("section vtkImageReslice - skipped: needs a diagonal affine")
        return
    im = vtk.vtkImageData()
    im.SetDimensions(*a.shape)
    im.SetSpacing(*sp)
    im.SetOrigin(*aff[:3, 3])
    im.GetPointData().SetScalars(numpy_support.numpy_to_vtk(a.ravel(order='F'), deep=1))
    su = np.linalg.norm(ux)
    nz = np.cross(ux, uy)
    nz /= np.linalg.norm(nz)
    axes = vtk.vtkMatrix4x4()
    for r in range(3):
        axes.SetElement(r, 0, ux[r] / su)
        axes.SetElement(r, 1, uy[r] / su)
        axes.SetElement(r, 2, nz[r])
        axes.SetElement(r, 3, org[r])
    for t in (1, 2):
        rs = vtk.vtkImageReslice()
        rs.SetInputData(im)
        rs.SetResliceAxes(axes)
        rs.SetOutputDimensionality(2)
        rs.SetOutputSpacing(su, su, 1)
        rs.SetOutputOrigin(0, 0, 0)
        rs.SetOutputExtent(0, 511, 0, 511, 0, 0)
        rs.SetInterpolationModeToLinear()
        rs.SetNumberOfThreads(t)
        def run():
            rs.Modified()
            rs.Update()
        print("section vtkImageReslice %d %.3f -" % (t, med(run, reps)))


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), [float(x) for x in sys.argv[3:12]])
