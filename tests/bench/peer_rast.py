"""Peer timing for tests/bench/run_rast.sh: VTK's OpenGL renderer (offscreen,
under xvfb-run; on this machine Mesa's llvmpipe software rasteriser, its
thread count from LP_NUM_THREADS) rendering the same PLY mesh at the same
size and view, Gouraud-shaded as VTK does by default, and reading the pixels
back (anamica's time includes making the image in memory).
Usage: peer_rast.py MESH.ply W H THREADS [REPS] [OUT.png]
Prints "rast-WxH vtk THREADS MEDIAN_MS GL_RENDERER" or "... skipped: why"."""
import math
import sys
import time


def main(a):
    path, w, h, th = a[0], int(a[1]), int(a[2]), a[3]
    reps = int(a[4]) if len(a) > 4 else 15
    try:
        import vtk
    except ImportError as e:
        print("rast-%dx%d vtk %s skipped: %s" % (w, h, th, e))
        return
    rd = vtk.vtkPLYReader()
    rd.SetFileName(path)
    rd.Update()
    mp = vtk.vtkPolyDataMapper()
    mp.SetInputConnection(rd.GetOutputPort())
    mp.ScalarVisibilityOff()
    mp.Update()
    ac = vtk.vtkActor()
    ac.SetMapper(mp)
    ac.GetProperty().SetColor(225 / 255.0, 190 / 255.0, 160 / 255.0)
    ac.GetProperty().SetSpecular(0.25)
    ac.GetProperty().SetSpecularPower(24)
    ren = vtk.vtkRenderer()
    ren.AddActor(ac)
    ren.SetBackground(0, 0, 0)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(w, h)
    win.AddRenderer(ren)
    # the same view as bench_rast: az 30, el 10 in anamica's convention
    az, el = math.radians(30), math.radians(10)
    d = (-math.sin(az) * math.cos(el), math.cos(az) * math.cos(el), math.sin(el))
    cam = ren.GetActiveCamera()
    cam.SetFocalPoint(0, 0, 0)
    cam.SetPosition(d[0] * 1000, d[1] * 1000, d[2] * 1000)
    cam.SetViewUp(0, 0, 1)
    cam.OrthogonalizeViewUp()
    cam.ParallelProjectionOn()
    ren.ResetCamera()
    arr = vtk.vtkUnsignedCharArray()
    win.Render()
    win.GetPixelData(0, 0, w - 1, h - 1, 1, arr, 0)
    ts = []
    for i in range(reps):
        cam.Azimuth(0.5 if i % 2 else -0.5)   # a changed view, as when turning the head
        t0 = time.perf_counter()
        win.Render()
        win.GetPixelData(0, 0, w - 1, h - 1, 1, arr, 0)
        ts.append((time.perf_counter() - t0) * 1e3)
    ts.sort()
    gl = "unknown"
    try:
        info = win.ReportCapabilities()
        for line in info.splitlines():
            if "OpenGL renderer" in line:
                gl = line.split(":", 1)[1].strip().replace(" ", "_")
    except Exception:
        pass
    print("rast-%dx%d vtk %s %.2f %s" % (w, h, th, ts[len(ts) // 2], gl))
    if len(a) > 5:
        wf = vtk.vtkWindowToImageFilter()
        wf.SetInput(win)
        wf.Update()
        pw = vtk.vtkPNGWriter()
        pw.SetFileName(a[5])
        pw.SetInputConnection(wf.GetOutputPort())
        pw.Write()


if __name__ == "__main__":
    main(sys.argv[1:])
