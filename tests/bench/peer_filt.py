"""Peer timings for tests/bench/run_filt.sh: OpenCV (cv2) and scipy.ndimage
on the same float32 images bench_filt wrote (OUTDIR/bench-filt-NAME.mha),
under the same border rule (replicate = cv2.BORDER_REPLICATE = scipy's
mode='nearest').  Prints "METHOD PEER INPUT THREADS MEDIAN_MS" lines, or
"METHOD PEER - skipped: why".  Equalisation: cv2.equalizeHist takes 8-bit
images, so it gets the image scaled to 0..255 (as the issue's figure);
scipy has none, skimage.exposure.equalize_hist stands in."""
import sys
import time

import numpy as np


def med(f, reps=41):
    f()
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        ts.append((time.perf_counter() - t0) * 1e3)
    ts.sort()
    return ts[len(ts) // 2]


def read_mha(path):
    with open(path, "rb") as fp:
        data = fp.read()
    hdr = {}
    pos = 0
    while True:
        end = data.index(b"\n", pos)
        line = data[pos:end].decode("ascii").strip()
        pos = end + 1
        k, _, v = line.partition("=")
        hdr[k.strip()] = v.strip()
        if k.strip() == "ElementDataFile":
            break
    dims = [int(x) for x in hdr["DimSize"].split()]
    assert hdr["ElementType"] == "MET_FLOAT", hdr["ElementType"]
    assert hdr.get("CompressedData", "False") == "False"
    a = np.frombuffer(data[pos:pos + 4 * dims[0] * dims[1]], dtype="<f4")
    return np.ascontiguousarray(a.reshape(dims[1], dims[0]))


def main(outdir, names):
    for name in names:
        a = read_mha("%s/bench-filt-%s.mha" % (outdir, name))
        lo, hi = float(a.min()), float(a.max())
        a8 = np.clip((a - lo) * (255.0 / max(hi - lo, 1e-30)), 0, 255).astype(np.uint8)
        try:
            import cv2
            R = cv2.BORDER_REPLICATE
            ops = {
                "gauss1.5": lambda: cv2.GaussianBlur(a, (13, 13), 1.5, borderType=R),
                "sobel-mag": lambda: cv2.magnitude(
                    cv2.Sobel(a, cv2.CV_32F, 1, 0, ksize=3, borderType=R),
                    cv2.Sobel(a, cv2.CV_32F, 0, 1, ksize=3, borderType=R)),
                "laplace": lambda: cv2.Laplacian(a, cv2.CV_32F, ksize=1, borderType=R),
                "equalize": lambda: cv2.equalizeHist(a8),
                "zoom1024": lambda: cv2.resize(a, (1024, 1024), interpolation=cv2.INTER_LINEAR),
            }
            for th in (1, 2):
                cv2.setNumThreads(th)
                for k, f in ops.items():
                    print("%s opencv %s %d %.4f" % (k, name, th, med(f)))
        except ImportError as e:
            print("all opencv - skipped: %s" % e)
        try:
            import scipy.ndimage as nd
            ops = {
                "gauss1.5": lambda: nd.gaussian_filter(a, 1.5, mode="nearest", truncate=4.0),
                "sobel-mag": lambda: np.hypot(nd.sobel(a, 1, mode="nearest"),
                                              nd.sobel(a, 0, mode="nearest")),
                "laplace": lambda: nd.laplace(a, mode="nearest"),
                "zoom1024": lambda: nd.zoom(a, (1024 / a.shape[0], 1024 / a.shape[1]), order=1,
                                            mode="nearest", grid_mode=True),
            }
            for k, f in ops.items():
                print("%s scipy %s 1 %.4f" % (k, name, med(f)))
        except ImportError as e:
            print("all scipy - skipped: %s" % e)
        try:
            from skimage import exposure
            print("equalize skimage %s 1 %.4f"
                  % (name, med(lambda: exposure.equalize_hist(a, nbins=4096), 9)))
        except ImportError as e:
            print("equalize skimage - skipped: %s" % e)


main(sys.argv[1], sys.argv[2:])
