#!/usr/bin/python3
"""make_seeds.py - writes the small seed corpora in tests/fuzz/corpus/ (run
from the repository root with /usr/bin/python3; needs numpy, nibabel, PIL).
Every seed is a few KB at most; the DICOM seeds are CT_small.dcm and
MR_small.dcm with the image cropped to 8x8 (header kept)."""
import gzip
import io
import math
import os
import struct
import zipfile
import zlib

import nibabel as nib
import numpy as np
from PIL import Image

C = "tests/fuzz/corpus"


def put(target, name, data):
    os.makedirs(f"{C}/{target}", exist_ok=True)
    with open(f"{C}/{target}/{name}", "wb") as f:
        f.write(data)


def nii_bytes(arr, aff, big=False, gz=False, slope=None):
    img = nib.Nifti1Image(arr, aff)
    if big:
        img = nib.Nifti1Image(arr.astype(arr.dtype.newbyteorder(">")), aff,
                              header=img.header.as_byteswapped(">"))
    if slope is not None:
        img.header.set_slope_inter(*slope)
    b = img.to_bytes()
    return gzip.compress(b) if gz else b


def seeds_nii():
    r = np.random.default_rng(1)
    aff = np.diag([0.5, 0.7, 2.0, 1.0])
    aff[:3, 3] = [-10, 5, 3]
    put("nii", "i16.nii", nii_bytes(r.integers(-1000, 1000, (4, 3, 2)).astype(np.int16), aff))
    put("nii", "u8.nii.gz", nii_bytes(r.integers(0, 255, (3, 3, 3)).astype(np.uint8), aff, gz=True))
    put("nii", "f32be.nii", nii_bytes(r.random((2, 3, 2)).astype(np.float32), aff, big=True))
    put("nii", "f64_4d.nii", nii_bytes(r.random((2, 2, 2, 3)), aff))
    put("nii", "u16_slope.nii", nii_bytes(np.arange(8, dtype=np.uint16).reshape(2, 2, 2),
                                          np.eye(4), slope=(2.0, -5.0)))
    h = nib.Nifti1Image(np.zeros((2, 2, 2), np.int32), aff)
    h.header.set_qform(aff, 1)
    h.header.set_sform(None, 0)
    put("nii", "i32_qform.nii", h.to_bytes())


def mha(hdr, data, compress=False):
    if compress:
        data = zlib.compress(data)
        hdr += f"CompressedData = True\nCompressedDataSize = {len(data)}\n"
    return (hdr + "ElementDataFile = LOCAL\n").encode() + data


def seeds_mha():
    base = ("ObjectType = Image\nNDims = 3\nDimSize = 3 2 2\nElementType = MET_SHORT\n"
            "ElementSpacing = 0.5 0.5 2\nOffset = 1 2 3\n"
            "TransformMatrix = 1 0 0 0 1 0 0 0 1\nBinaryDataByteOrderMSB = False\n")
    d = np.arange(12, dtype="<i2").tobytes()
    put("mha", "short.mha", mha(base, d))
    put("mha", "short_z.mha", mha(base, d, compress=True))
    put("mha", "uchar2d.mha", mha("ObjectType = Image\nNDims = 2\nDimSize = 4 3\n"
                                  "ElementType = MET_UCHAR\nElementSize = 1 1\n",
                                  bytes(range(12))))
    put("mha", "float_msb.mha", mha("NDims = 3\nDimSize = 2 2 1\nElementType = MET_FLOAT\n"
                                    "ElementByteOrderMSB = True\nPosition = 0 0 0\n"
                                    "Orientation = 0 1 0 1 0 0 0 0 1\n",
                                    np.arange(4, dtype=">f4").tobytes()))
    put("mha", "double4d.mha", mha("NDims = 4\nDimSize = 2 1 1 2\nElementType = MET_DOUBLE\n"
                                   "HeaderSize = -1\n", np.arange(4, dtype="<f8").tobytes()))


def dcm_crop(path, n=8):
    """Walks the top level of an explicit or implicit little-endian file and
    rewrites Rows/Columns to n and the Pixel Data to n*n samples."""
    b = bytearray(open(path, "rb").read())
    pos = 132
    out = bytearray(b[:132])
    explicit = True
    bits = 16
    while pos + 8 <= len(b):
        g, el = struct.unpack_from("<HH", b, pos)
        exp = explicit or g == 2
        vr = bytes(b[pos + 4:pos + 6])
        if exp and vr in (b"OB", b"OW", b"OF", b"SQ", b"UT", b"UN"):
            ln = struct.unpack_from("<I", b, pos + 8)[0]
            hl = 12
        elif exp:
            ln = struct.unpack_from("<H", b, pos + 6)[0]
            hl = 8
        else:
            ln = struct.unpack_from("<I", b, pos + 4)[0]
            hl = 8
        val = bytes(b[pos + hl:pos + hl + ln])
        head = bytes(b[pos:pos + hl])
        if (g, el) == (2, 0x10):
            explicit = not val.rstrip(b"\0 ").endswith(b"1.2.840.10008.1.2")
        if (g, el) in ((0x28, 0x10), (0x28, 0x11)):
            val = struct.pack("<H", n)
        if (g, el) == (0x28, 0x100):
            bits = struct.unpack("<H", val)[0]
        if (g, el) == (0x7FE0, 0x10):
            val = val[:n * n * bits // 8]
            head = head[:-4] + struct.pack("<I", len(val))
            out += head + val
            break
        if (g, el) == (2, 0):   # meta group length: recomputed below
            pass
        out += head + val
        pos += hl + ln
    return bytes(out)


def seeds_dcm():
    put("dcm", "ct_small_8x8.dcm", dcm_crop("samples/CT_small.dcm"))
    put("dcm", "mr_small_8x8.dcm", dcm_crop("samples/MR_small.dcm"))


def png_bytes(im, **kw):
    f = io.BytesIO()
    im.save(f, format="PNG", **kw)
    return f.getvalue()


def seeds_png():
    r = np.random.default_rng(2)
    put("png", "g8.png", png_bytes(Image.fromarray(r.integers(0, 255, (5, 6)).astype(np.uint8))))
    g16 = r.integers(0, 65535, (4, 3)).astype(np.uint16)
    put("png", "g16.png", png_bytes(Image.fromarray(g16)))
    rgb = Image.fromarray(r.integers(0, 255, (4, 4, 3)).astype(np.uint8))
    put("png", "rgb.png", png_bytes(rgb))
    rgba = r.integers(0, 255, (3, 3, 4)).astype(np.uint8)
    put("png", "rgba.png", png_bytes(Image.fromarray(rgba)))
    put("png", "pal.png", png_bytes(rgb.convert("P")))
    put("png", "p5.pgm", b"P5\n3 2\n255\n" + bytes(range(6)))
    put("png", "p5_16.pgm", b"P5\n2 2\n65535\n" + bytes(range(8)))
    put("png", "p2.pgm", b"P2\n# c\n2 2\n15\n0 5\n10 15\n")


def seeds_npy():
    def npy(a):
        f = io.BytesIO()
        np.save(f, a)
        return f.getvalue()
    put("npy", "i2.npy", npy(np.arange(24, dtype="<i2").reshape(2, 3, 4)))
    put("npy", "f8be.npy", npy(np.arange(6, dtype=">f8").reshape(2, 3)))
    put("npy", "u1f.npy", npy(np.asfortranarray(np.arange(12, dtype=np.uint8).reshape(3, 4))))
    put("npy", "b1.npy", npy(np.array([[True, False], [False, True]])))
    for name, comp in (("stored.npz", zipfile.ZIP_STORED), ("deflated.npz", zipfile.ZIP_DEFLATED)):
        f = io.BytesIO()
        with zipfile.ZipFile(f, "w", comp) as z:
            z.writestr("arr_0.npy", npy(np.arange(8, dtype="<f4").reshape(2, 4)))
        put("npy", name, f.getvalue())


def seeds_raw():
    put("raw", "u8", b"2,2,2\n\n\n\n\n" + bytes(range(8)))
    put("raw", "i16be", b"3,2,1\nint16\nbig\n0.5,0.5,2\n4\n" + bytes(16))
    put("raw", "f32", b"2,1,1\nfloat32\nlittle\n1,1,1\n0\n" + struct.pack("<2f", 1.5, -2))
    put("raw", "f64", b"1,1,2\nfloat64\n\n\n8\n" + bytes(24))
    put("raw", "u16gz", b"2,2,1\nuint16\n\n\n\n" + gzip.compress(bytes(range(8))))


def seeds_menu():
    for name in ("anamica.menu", "vi.menu"):
        put("menu", name, open(f"keymaps/{name}", "rb").read()[:4096])


def seeds_calc():
    ex = ["b = a + sobel(a)", "m = gauss(a, 2); b = clamp(a - m, -50, 50)",
          "-(a * 2.5e-1) / (b - .5)", "max(a, b) - min(a, 3)", "sqrt(a) + abs(b)",
          "x = a; y = x * x; y / 0", "invgauss(a, 1, 0.5)", "a + c"]
    for i, s in enumerate(ex):
        put("calc", f"e{i}", s.encode())


def seeds_contour():
    tri = "[[1, 2], [3, 4], [5, 0]]"
    put("contour", "z2", f'{{"axis": "z", "contours": [{{"slice": 3, "points": {tri}}},\n'
        f' {{"slice": 4, "points": [[1.5, 2.25], [3e0, 4], [5, -0.5], [2, 2]]}}]}}\n'.encode())
    put("contour", "y1", f'{{"contours": [{{"points": {tri}, "slice": 0}}], "axis": "y"}}'
        .encode())
    put("contour", "keys", ('{"name": "ventricle \\"left\\"", "meta": {"by": [1, null, true,'
                            f' false, {{"a": []}}]}}, "contours": [{{"slice": 7, "id": "x", '
                            f'"points": {tri}}}]}}').encode())
    put("contour", "gap", f'{{"contours": [{{"slice": 3, "points": {tri}}}, {{"slice": 5, '
        f'"points": {tri}}}]}}'.encode())
    put("contour", "bad", b'{"contours": [{"slice": 3, "points": [[1, 2], [3 4]]}]}')
    put("contour", "circle", ('{"axis": "x", "contours": [' + ", ".join(
        '{"slice": %d, "points": [%s]}' % (k, ", ".join(
            "[%.4f, %.4f]" % (8 + 5 * math.cos(2 * math.pi * i / 12),
                              8 + 5 * math.sin(2 * math.pi * i / 12)) for i in range(12)))
        for k in range(4, 9)) + "]}").encode())


# pipeline: the byte layout of tests/fuzz/pipeline.h (a number is a tag and
# its bytes: pl_num).
def pn_int(k):
    return bytes([k + 195])  # -35..34


def pn_e(m, ex):
    return bytes([ex + 12, m & 0xFF])  # m / 16 * 10^ex, m -128..127, ex -12..12


def pn_frac(f):
    return bytes([240, round(f * 255)])


def pn_raw(d):
    return bytes([255]) + struct.pack("<d", d)


def pipeline_seed(dims, vtype, geom, opts, samples, slope=None):
    b = bytes([d - 1 for d in dims]) + bytes([vtype - 1, (len(geom) == 12) | (2 * bool(slope))])
    b += b"".join(geom)
    if slope:
        b += slope[0] + slope[1]
    return b + opts + samples


def pipeline_opts(level, az, el, flags=0, steps=0x23, cut=0x15, sflags=0x06):
    return (level + bytes([0, flags]) + az + el + pn_int(10) + pn_e(24, 0) + pn_e(8, 0)
            + pn_int(2) + pn_int(5) + pn_int(0)                     # roll zoom step cut.. window
            + bytes([128, 100, 160]) + pn_int(1) + pn_int(2) + pn_int(3)  # point, normal
            + bytes([sflags]) + pn_e(8, 0)                          # section flags, spacing
            + bytes([128, 0, 128, 128, 255, 128, steps, cut])       # entry, target (fractions)
            + pn_int(20) + pn_int(30)                               # threshold
            + pn_int(0) + pn_int(0) + pn_int(0) + pn_int(3) + pn_int(4) + pn_int(2)
            + bytes([0, 4, 2, 3, 2, 5, 6, 0x21]))                   # slice, compare


def seeds_pipeline():
    one = [pn_int(1)] * 3
    ramp = bytes((i * 37 + (i // 8) * 11) & 0xFF for i in range(512))
    put("pipeline", "u8_ramp", pipeline_seed((8, 8, 8), 1, one, pipeline_opts(
        pn_e(80, 1), pn_int(30), pn_int(20)), ramp))
    sph = b"".join(struct.pack("<h", int(1000 - 60 * ((x - 4.5) ** 2 + (y - 4.5) ** 2
                                                     + (z - 2.5) ** 2)))
                   for z in range(6) for y in range(10) for x in range(10))
    put("pipeline", "i16_sphere", pipeline_seed((10, 10, 6), 3, [pn_e(8, 0), pn_e(11, 0),
                                                                 pn_e(40, 0)],
                                                pipeline_opts(pn_e(80, 1), pn_int(-20),
                                                              pn_int(10), 0x4b), sph))
    c, sn = math.cos(0.5), math.sin(0.5)
    rot = [c, -sn, 0.2, 10, sn, c, 0, -5, 0.1, 0, -1.5, 3]   # oblique, mirrored, sheared
    f32 = b"".join(struct.pack("<f", math.sin(i * 0.3) * 50) for i in range(6 * 7 * 5))
    put("pipeline", "f32_oblique", pipeline_seed((6, 7, 5), 7, [pn_raw(v) for v in rot],
                                                 pipeline_opts(pn_int(10), pn_int(-33),
                                                               pn_int(-30), 0x96, 0x47, 0x80,
                                                               0x01), f32))
    put("pipeline", "aniso", pipeline_seed((12, 3, 4), 4, [pn_e(16, 5), pn_e(16, -5),
                                                           pn_e(16, 0)],
                                           pipeline_opts(pn_int(2), pn_int(0), pn_int(0)),
                                           bytes(range(96))))
    put("pipeline", "huge_spacing", pipeline_seed((8, 8, 8), 3, [pn_raw(1e200), pn_raw(1e200),
                                                                 pn_int(1)],
                                                  pipeline_opts(pn_int(0), pn_int(0),
                                                                pn_int(0)), b""))
    f64 = b"".join(struct.pack("<d", v) for v in [float("nan"), 1.0, -3.5, float("inf"), 2.0,
                                                   0.0, 7.25, 1e300] * 4)
    put("pipeline", "f64_nan_slope", pipeline_seed((4, 4, 2), 8, one, pipeline_opts(
        pn_e(16, 0), pn_int(15), pn_int(-15), 0x3f), f64, (pn_e(32, 0), pn_int(-7))))
    put("pipeline", "one_voxel", pipeline_seed((1, 1, 1), 2, one, pipeline_opts(
        pn_int(0), pn_int(0), pn_int(0)), b"\x05"))


for f in (seeds_nii, seeds_mha, seeds_dcm, seeds_png, seeds_npy, seeds_raw, seeds_menu,
          seeds_calc, seeds_contour, seeds_pipeline):
    f()
