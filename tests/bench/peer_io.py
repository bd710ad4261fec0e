"""Peer timings for tests/bench.sh: nibabel (+numpy) for loading and slicing,
and libpng via OpenCV or imageio for PNG writing, when installed.  Prints
"NAME PEER INPUT MEDIAN_MS" lines, or "NAME PEER - skipped: why"."""
import sys
import time


def med(f, reps=9):
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        ts.append((time.perf_counter() - t0) * 1e3)
    ts.sort()
    return ts[len(ts) // 2]


def main(args):
    try:
        import nibabel as nib
        import numpy as np
    except ImportError as e:
        print("load nibabel - skipped: %s" % e)
        return
    pairs = list(zip(args[0::2], args[1::2]))
    for name, path in pairs:
        if name == "slice":
            img = nib.load(path)
            a = np.asarray(img.dataobj, dtype=np.float32)
            # the same work as anamica: the slice in display order, as a new array
            print("slice-axial nibabel %s %.4f"
                  % (path, med(lambda: np.ascontiguousarray(a[::-1, ::-1, a.shape[2] // 2].T))))
            print("slice-coronal nibabel %s %.4f"
                  % (path, med(lambda: np.ascontiguousarray(a[::-1, a.shape[1] // 2, ::-1].T))))
            print("slice-sagittal nibabel %s %.4f"
                  % (path, med(lambda: np.ascontiguousarray(a[a.shape[0] // 2, ::-1, ::-1].T))))
            sl = np.clip(a[:, :, 90].T * (255.0 / 200.0), 0, 255).astype(np.uint8)
            try:
                import cv2
                print("png-write opencv %s %.3f"
                      % (path, med(lambda: cv2.imwrite("build/bench-peer.png", sl))))
            except ImportError as e:
                print("png-write opencv - skipped: %s" % e)
        else:
            def load():
                im = nib.load(path)
                im.get_fdata(dtype=np.float32)
            print("%s nibabel %s %.3f" % (name, path, med(load)))


main(sys.argv[1:])
