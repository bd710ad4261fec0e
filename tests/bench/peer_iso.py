"""Peer timings for tests/bench/run_iso.sh: vtkFlyingEdges3D (1 and 2 threads
when VTK's SMP backend allows), vtkMarchingCubes and skimage's Lewiner
marching cubes on the same NIfTI volume at the same level.  Prints
"iso PEER FILE THREADS MEDIAN_MS TRIANGLES" lines or "iso PEER - skipped: why".
Usage: peer_iso.py FILE LEVEL REPS"""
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


def main(path, level, reps):
    try:
        import nibabel as nib
        import numpy as np
    except ImportError as e:
        print("iso nibabel - skipped: %s" % e)
        return
    raw = np.asarray(nib.load(path).dataobj)
    a = raw.astype(np.float32)
    try:
        import vtk
        from vtk.util import numpy_support
        img = vtk.vtkImageData()
        img.SetDimensions(*a.shape)
        img.SetSpacing(1.0, 1.0, 1.0)
        # VTK on the file's own type (its fastest path; uint8 for ch2)
        vt = {np.dtype(np.uint8): vtk.VTK_UNSIGNED_CHAR, np.dtype(np.int16): vtk.VTK_SHORT,
              np.dtype(np.float32): vtk.VTK_FLOAT}.get(raw.dtype)
        src = raw if vt is not None else a
        flat = np.ascontiguousarray(src.transpose(2, 1, 0)).ravel()
        arr = numpy_support.numpy_to_vtk(flat, deep=True,
                                         array_type=vt if vt is not None else vtk.VTK_FLOAT)
        img.GetPointData().SetScalars(arr)
        smp = vtk.vtkSMPTools
        backend = smp.GetBackend() if hasattr(smp, "GetBackend") else "?"
        for threads in (1, 2):
            if threads > 1 and backend == "Sequential":
                print("iso vtkFlyingEdges3D - skipped: VTK SMP backend is Sequential (2 threads)")
                continue
            smp.Initialize(threads)
            fe = vtk.vtkFlyingEdges3D()
            fe.SetInputData(img)
            fe.SetValue(0, level)
            fe.ComputeNormalsOn()
            fe.ComputeScalarsOff()   # anamica outputs points, normals, triangles

            def run():
                fe.Modified()
                fe.Update()
            ms = med(run, reps)
            print("iso vtkFlyingEdges3D %s %d %.3f %d" % (path, threads, ms,
                                                           fe.GetOutput().GetNumberOfCells()))
        smp.Initialize(1)
        mc = vtk.vtkMarchingCubes()
        mc.SetInputData(img)
        mc.SetValue(0, level)
        mc.ComputeNormalsOn()
        mc.ComputeScalarsOff()

        def run_mc():
            mc.Modified()
            mc.Update()
        ms = med(run_mc, max(3, reps // 3))
        print("iso vtkMarchingCubes %s 1 %.3f %d" % (path, ms, mc.GetOutput().GetNumberOfCells()))
    except ImportError as e:
        print("iso vtk - skipped: %s" % e)
    try:
        from skimage import measure
        out = {}

        def run_sk():
            out["f"] = measure.marching_cubes(a, level)[1]
        ms = med(run_sk, max(3, reps // 3))
        print("iso skimage %s 1 %.3f %d" % (path, ms, len(out["f"])))
    except ImportError as e:
        print("iso skimage - skipped: %s" % e)


main(sys.argv[1], float(sys.argv[2]), int(sys.argv[3]) if len(sys.argv) > 3 else 9)
