"""Peer timing for tests/bench/run_vren.sh: VTK's vtkFixedPointVolumeRayCastMapper
(CPU ray casting) in an offscreen render window of the same size (run under
xvfb-run -a), the same view as bench_vren (az 0 el 0: the eye anterior, up
superior, orthographic, the volume's bounding sphere filling the window),
sample distance 1 voxel (the smallest spacing), and transfer functions like
anamica's presets:
  skin     surface: opacity stepping up at the isovalue (0.16 max) over 2
           units (0.01 max when that is less: float phantoms of range 0..1),
           Phong shading on (VTK has no Levoy isovalue-contour mode);
  brain    transparent: anamica's region-boundary tissue opacities, times a
           gradient-opacity ramp up to anamica's grad_ref, shading on;
  vessels  maximum intensity projection.
VREN_PEER_STEPS (default 0.5,0.25,0.125): more sample distances (voxels),
each printed with a " step=S" suffix, for the comparison at equal error.
Usage: peer_vren.py FILE NAME PRESET THREADS[,THREADS...] [REPS] [OUT.png]
Prints, for each thread count, "vren-PRESET NAME THREADS MEDIAN_MS vtk RMSE
PSNR" or "vren-PRESET NAME THREADS - skipped: why".  RMSE (over all pixels and
RGB channels, 8 bit 0..255) and PSNR dB: the last frame of each count (read
back with vtkWindowToImageFilter, at the unjittered camera) against VTK's own
reference of the same scene, sample distance min spacing / VREN_REF_DIV
(default 16), image sample distance 1, rendered once after all timed frames.
The frame against VTK's reference, not anamica's: the transfer functions
differ, so a cross comparison would measure them, not the sampling.
OUT.png: the last thread count's frame."""
import math
import os
import sys
import time


def tissues(preset, m):
    """anamica's MRI presets (src/alg/tf.c) as (value, opacity) lists, m = max."""
    if preset == "brain":
        return [(0.28 * m, 0.0), (0.35 * m, 0.35), (0.41 * m, 0.35), (0.46 * m, 0.0)]
    return [(0.16 * m, 1.0)]


def main(a):
    path, name, preset = a[0], a[1], a[2]
    ths = [int(t) for t in a[3].split(",")]
    reps = int(a[4]) if len(a) > 4 else 7
    out = a[5] if len(a) > 5 else None
    div = float(os.environ.get("VREN_REF_DIV", "16") or 16)
    div = div if div >= 1 else 16.0
    tags = ["vren-%s %s %d" % (preset, name, th) for th in ths]
    try:
        import numpy as np
        import nibabel as nib
        import vtk
        from vtk.util import numpy_support
    except ImportError as e:
        for tag in tags:
            print("%s - skipped: %s" % (tag, e))
        return
    img = nib.load(path)
    arr = np.asarray(img.dataobj)
    if arr.ndim > 3:
        arr = arr[..., 0]
    arr = np.ascontiguousarray(arr.astype(np.float32 if arr.dtype.kind == "f" else arr.dtype))
    if arr.dtype not in (np.uint8, np.int16, np.uint16, np.float32):
        arr = arr.astype(np.float32)
    sp = [float(s) for s in img.header.get_zooms()[:3]]
    m = float(arr.max())
    im = vtk.vtkImageData()
    im.SetDimensions(*arr.shape)
    im.SetSpacing(*sp)
    # x fastest in VTK: the numpy array in Fortran order
    flat = numpy_support.numpy_to_vtk(arr.ravel(order="F"), deep=True)
    im.GetPointData().SetScalars(flat)
    mp = vtk.vtkFixedPointVolumeRayCastMapper()
    mp.SetInputData(im)
    mp.AutoAdjustSampleDistancesOff()
    mp.LockSampleDistanceToInputSpacingOff()
    mp.SetImageSampleDistance(1.0)
    mp.SetSampleDistance(min(sp))
    mp.SetInteractiveSampleDistance(min(sp))
    prop = vtk.vtkVolumeProperty()
    prop.SetInterpolationTypeToLinear()
    col = vtk.vtkColorTransferFunction()
    op = vtk.vtkPiecewiseFunction()
    if preset == "vessels":
        mp.SetBlendModeToMaximumIntensity()
        col.AddRGBPoint(0.3 * m, 0, 0, 0)
        col.AddRGBPoint(0.8 * m, 1, 1, 1)
        op.AddPoint(0, 1.0)
        op.AddPoint(m, 1.0)
    elif preset == "brain":
        for v, o in tissues(preset, m):
            op.AddPoint(v, o)
        col.AddRGBPoint(0.35 * m, 230 / 255.0, 200 / 255.0, 190 / 255.0)
        col.AddRGBPoint(0.41 * m, 245 / 255.0, 240 / 255.0, 225 / 255.0)
        g = vtk.vtkPiecewiseFunction()
        # anamica: min(1, |g| / grad_ref) times the ceiling falling from
        # grad_max / 2 to grad_max (grad_ref 0.04 max, grad_max 0.12 max)
        g.AddPoint(0, 0.0)
        g.AddPoint(0.04 * m, 1.0)
        g.AddPoint(0.06 * m, 1.0)
        g.AddPoint(0.12 * m, 0.0)
        prop.SetGradientOpacity(g)
        prop.ShadeOn()
    else:
        v = 0.16 * m
        op.AddPoint(v - min(2.0, 0.01 * m), 0.0)
        op.AddPoint(v, 1.0)
        op.AddPoint(m, 1.0)
        col.AddRGBPoint(0, 225 / 255.0, 180 / 255.0, 150 / 255.0)
        prop.ShadeOn()
    prop.SetColor(col)
    prop.SetScalarOpacity(op)
    prop.SetAmbient(0.15)
    prop.SetDiffuse(0.75)
    prop.SetSpecular(0.25)
    prop.SetSpecularPower(24)
    vol = vtk.vtkVolume()
    vol.SetMapper(mp)
    vol.SetProperty(prop)
    ren = vtk.vtkRenderer()
    ren.AddVolume(vol)
    ren.SetBackground(0, 0, 0)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    w = 512
    win.SetSize(w, w)
    win.AddRenderer(ren)
    # the footprint [-0.5, n - 0.5] voxels, as anamica's scene box
    lo = [-0.5 * s for s in sp]
    hi = [(n - 0.5) * s for n, s in zip(arr.shape, sp)]
    c = [(l + h) / 2 for l, h in zip(lo, hi)]
    r = 0.5 * math.sqrt(sum((h - l) ** 2 for l, h in zip(lo, hi)))
    cam = ren.GetActiveCamera()
    cam.ParallelProjectionOn()
    cam.SetFocalPoint(*c)
    cam.SetPosition(c[0], c[1] + 4 * r, c[2])
    cam.SetViewUp(0, 0, 1)
    cam.SetParallelScale(r)
    cam.SetClippingRange(r, 8 * r)

    def frame():
        """The window's RGB frame as 8-bit values (renders it again)."""
        w2i = vtk.vtkWindowToImageFilter()
        w2i.SetInput(win)
        w2i.SetInputBufferTypeToRGB()
        w2i.ReadFrontBufferOff()
        w2i.Update()
        d = w2i.GetOutput()
        f = numpy_support.vtk_to_numpy(d.GetPointData().GetScalars()).astype(np.float64)
        return f, d

    rows = []
    # VREN_PEER_STEPS: sample distances (voxels) timed besides 1, so that the
    # bench can compare at equal error (VTK's fastest step whose error is at
    # most anamica's)
    steps = [1.0]
    for s in os.environ.get("VREN_PEER_STEPS", "0.5,0.25,0.125").split(","):
        if s.strip() and float(s) > 0 and float(s) != 1.0:
            steps.append(float(s))
    for st, th in [(st, th) for st in steps for th in ths]:
        mp.SetSampleDistance(min(sp) * st)
        mp.SetInteractiveSampleDistance(min(sp) * st)
        mp.SetNumberOfThreads(th)
        win.Render()
        ts = []
        off = 0
        for k in range(reps):
            # a tiny change of view so that every render casts all rays again
            da = 1e-4 if k % 2 else -1e-4
            cam.Azimuth(da)
            off += da
            t0 = time.perf_counter()
            win.Render()
            ts.append((time.perf_counter() - t0) * 1e3)
        ts.sort()
        # the frame compared: the last one's scene at the unjittered camera
        cam.Azimuth(-off)
        f, d = frame()
        rows.append(("vren-%s %s %d" % (preset, name, th), ts[len(ts) // 2], f, st))
    if out:
        pw = vtk.vtkPNGWriter()
        pw.SetFileName(out)
        pw.SetInputData(d)
        pw.Write()
    # the reference, once, after all timed frames
    mp.SetNumberOfThreads(os.cpu_count() or 1)
    mp.SetSampleDistance(min(sp) / div)
    mp.SetInteractiveSampleDistance(min(sp) / div)
    ref, _ = frame()
    for tag, ms, f, st in rows:
        err = math.sqrt(float(np.mean((f - ref) ** 2)))
        p = 20 * math.log10(255 / err) if err > 0 else float("inf")
        if st == 1.0:
            print("%s %.2f vtk %.3f %.2f" % (tag, ms, err, p))
        else:
            print("%s %.2f vtk %.3f %.2f step=%g" % (tag, ms, err, p, st))
        sys.stdout.flush()

if __name__ == "__main__":
    main(sys.argv[1:])
