#!/usr/bin/env python3
"""Makes the hostile inputs of tests/cli_hostile.sh (issue 14): small valid
files with one geometry value made absurd.  Run from the repository root:
python3 tests/data/hostile/make.py.  Needs only the standard library."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
SEED = os.path.join(HERE, "..", "..", "fuzz", "corpus", "dcm", "mr_small_8x8.dcm")


def put(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


def dcm_set(b, tag, text):
    """Replaces one short explicit-VR element's value (DS, IS, UI...) by
    text, padded to even length; the dataset has no group lengths to fix."""
    val = text.encode() + (b" " if len(text) % 2 else b"")
    key = struct.pack("<HH", *tag)
    i = b.find(key, 132)
    if i < 0:
        raise SystemExit("tag %04x,%04x not in the seed" % tag)
    ln = struct.unpack_from("<H", b, i + 6)[0]
    return b[:i + 6] + struct.pack("<H", len(val)) + val + b[i + 8 + ln:]


def dicom():
    seed = open(SEED, "rb").read()
    put("dcm_ps_1e200.dcm", dcm_set(seed, (0x28, 0x30), "1e200\\1e200"))
    put("dcm_ps_1e308.dcm", dcm_set(seed, (0x28, 0x30), "1e308\\1e308"))
    put("dcm_ps_nan.dcm", dcm_set(seed, (0x28, 0x30), "nan\\nan"))
    # a series whose first slice lies 200 mm from the other three (1.25 mm
    # apart): refused; one whose last gap is 4% longer: loaded with a warning
    for name, zs in (("dcm_uneven", (-200.0, 0.0, 1.25, 2.5)),
                     ("dcm_uneven_warn", (0.0, 1.25, 2.5, 3.8))):
        d = os.path.join(HERE, name)
        os.makedirs(d, exist_ok=True)
        for k, z in enumerate(zs):
            b = dcm_set(seed, (0x20, 0x32), "0\\0\\%g" % z)
            b = dcm_set(b, (0x20, 0x13), "%d" % (k + 1))
            with open(os.path.join(d, "s%d.dcm" % k), "wb") as f:
                f.write(b)


def mha(name, spacing, extra=""):
    hdr = ("ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementSpacing = %s\n%s"
           "ElementType = MET_SHORT\nElementDataFile = LOCAL\n" % (spacing, extra))
    data = b"".join(struct.pack("<h", (i * 37) % 200) for i in range(64))
    put(name, hdr.encode() + data)


def nii(name, pixdim, qform=0, sform=0):
    """A 4x4x4 int16 NIfTI-1 with the given pixdim[1..3]."""
    h = bytearray(348)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, 4, 4, 4, 1, 1, 1, 1)
    struct.pack_into("<hh", h, 70, 4, 16)                  # datatype int16, bitpix
    struct.pack_into("<8f", h, 76, 1.0, *pixdim, 1, 1, 1, 1)
    struct.pack_into("<f", h, 108, 352.0)                  # vox_offset
    struct.pack_into("<f", h, 112, 1.0)                    # scl_slope
    h[123] = 2                                             # xyzt_units: mm
    struct.pack_into("<hh", h, 252, qform, sform)
    h[344:348] = b"n+1\0"
    data = b"".join(struct.pack("<h", (i * 37) % 200) for i in range(64))
    put(name, bytes(h) + b"\0" * 4 + data)


def main():
    dicom()
    mha("mha_1e200.mha", "1e200 1e200 1")
    mha("mha_1e308.mha", "1e308 1e308 1")
    mha("mha_singular.mha", "1 1 1", "TransformMatrix = 1 0 0 1 0 0 0 0 0\n")
    nii("nii_negative.nii", (-1.0, -2.0, -3.0))
    nii("nii_nan.nii", (float("nan"), 1.0, 1.0))
    nii("nii_inf.nii", (1.0, float("inf"), 1.0))
    nii("nii_zero.nii", (1.0, 1.0, 0.0))
    # float samples holding -inf, inf and nan: `info --json` must stay JSON
    hdr = ("ObjectType = Image\nNDims = 3\nDimSize = 2 2 1\nElementSpacing = 1 1 1\n"
           "ElementType = MET_FLOAT\nElementDataFile = LOCAL\n")
    put("mha_inf.mha", hdr.encode() + struct.pack("<4f", float("-inf"), 0, float("inf"),
                                                   float("nan")))
    put("mha_nan.mha", hdr.encode() + struct.pack("<4f", *([float("nan")] * 4)))
    # raw: 8x8x8 int16 for --raw 8,8,8 --spacing 1e200,1e200,1
    put("raw_8.raw", bytes(8 * 8 * 8 * 2))


if __name__ == "__main__":
    main()
