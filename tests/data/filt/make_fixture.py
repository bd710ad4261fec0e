"""Makes tests/data/filt/ct24.mha: a 24x24 crop of samples/CT_small.dcm (HU,
float32) and the outputs of scipy.ndimage and OpenCV on it under the
replicate border rule, as the slices of one 24x24x9 float32 MetaImage:
  0 input                      5 scipy laplace
  1 scipy gaussian sigma 1.5   6 cv2 GaussianBlur 13x13 sigma 1.5
  2 scipy sobel axis=1 (x)     7 cv2 Sobel magnitude (3x3)
  3 scipy sobel axis=0 (y)     8 cv2 Laplacian ksize=1
  4 hypot of 2 and 3
Run once from the repository root (see README.md)."""
import sys

import cv2
import numpy as np
import scipy.ndimage as nd


def read_mha(path):
    data = open(path, "rb").read()
    pos, hdr = 0, {}
    while True:
        end = data.index(b"\n", pos)
        k, _, v = data[pos:end].decode().partition("=")
        hdr[k.strip()] = v.strip()
        pos = end + 1
        if k.strip() == "ElementDataFile":
            break
    nx, ny = [int(x) for x in hdr["DimSize"].split()][:2]
    return np.frombuffer(data[pos:pos + 4 * nx * ny], "<f4").reshape(ny, nx)


a = read_mha(sys.argv[1])[50:74, 50:74].astype(np.float32).copy()
R = cv2.BORDER_REPLICATE
sx = nd.sobel(a, 1, mode="nearest")
sy = nd.sobel(a, 0, mode="nearest")
out = [a, nd.gaussian_filter(a, 1.5, mode="nearest", truncate=4.0), sx, sy, np.hypot(sx, sy),
       nd.laplace(a, mode="nearest"), cv2.GaussianBlur(a, (13, 13), 1.5, borderType=R),
       cv2.magnitude(cv2.Sobel(a, cv2.CV_32F, 1, 0, ksize=3, borderType=R),
                     cv2.Sobel(a, cv2.CV_32F, 0, 1, ksize=3, borderType=R)),
       cv2.Laplacian(a, cv2.CV_32F, ksize=1, borderType=R)]
vol = np.stack([o.astype(np.float32) for o in out])
with open(sys.argv[2], "wb") as fp:
    fp.write(("ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
              "CompressedData = False\nElementSpacing = 1 1 1\nDimSize = 24 24 %d\n"
              "ElementType = MET_FLOAT\nElementDataFile = LOCAL\n" % len(out)).encode())
    fp.write(vol.astype("<f4").tobytes())
