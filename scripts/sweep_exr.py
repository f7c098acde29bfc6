#!/usr/bin/python3
"""sweep_exr.py - read the sample's EXR images (scanline, FLOAT or HALF channels, NO/ZIPS/ZIP
compression: what OpenEXR's default header writes) into a numpy array, for scripts/sweep.py's
picture chart. Python has no OpenEXR module on Debian 12 without extra packages, and the PNGs are
tone-mapped, so the signed errors and the contact mask are computed from the linear EXR values.

Format: the OpenEXR file layout (openexr.com, "OpenEXR File Layout"): magic, version, header
attributes up to an empty name, the chunk offset table, then chunks (y, size, data). ZIP data is
zlib-deflated after a byte predictor and a split of even and odd bytes (undone below).
"""
import struct
import zlib

import numpy as np

_MAGIC = 20000630
_COMPRESSION = {0: ("none", 1), 2: ("zips", 1), 3: ("zip", 16)}  # code: (name, scanlines per chunk)
_PIXEL = {1: (np.float16, 2), 2: (np.float32, 4)}  # HALF, FLOAT (UINT = 0 is not used by the sample)


class ExrError(ValueError):
    pass


def _header(data):
    if len(data) < 8 or struct.unpack_from("<i", data, 0)[0] != _MAGIC:
        raise ExrError("not an OpenEXR file")
    version = struct.unpack_from("<i", data, 4)[0]
    if version & 0x200 or version & 0x800 or version & 0x1000:  # tiled, deep, multi-part
        raise ExrError("only single-part scanline EXR files are supported")
    pos, attrs = 8, {}
    while True:
        end = data.index(b"\0", pos)
        name = data[pos:end].decode()
        pos = end + 1
        if not name:
            return attrs, pos
        end = data.index(b"\0", pos)
        kind = data[pos:end].decode()
        size = struct.unpack_from("<i", data, end + 1)[0]
        attrs[name] = (kind, data[end + 5:end + 5 + size])
        pos = end + 5 + size


def _channels(raw):
    out, pos = [], 0
    while raw[pos] != 0:
        end = raw.index(b"\0", pos)
        name = raw[pos:end].decode()
        ptype, _, xs, ys = struct.unpack_from("<iB3xii", raw, end + 1)  # type, pLinear, reserved, sampling
        if ptype not in _PIXEL or xs != 1 or ys != 1:
            raise ExrError("channel %s: unsupported pixel type or sampling" % name)
        out.append((name, ptype))
        pos = end + 1 + 16
    return out  # the file stores them sorted by name, which is this order


def _unzip(chunk, expected):
    t = np.frombuffer(zlib.decompress(chunk), dtype=np.uint8).astype(np.int32)
    if t.size != expected:
        raise ExrError("zip chunk of %d bytes, expected %d" % (t.size, expected))
    t = (np.cumsum(np.concatenate(([t[0]], t[1:] - 128))) & 0xFF).astype(np.uint8)  # predictor
    half = (t.size + 1) // 2
    out = np.empty_like(t)
    out[0::2], out[1::2] = t[:half], t[half:]
    return out.tobytes()


def read_exr(path):
    """Returns (channels dict name -> float32 array [h, w])."""
    with open(path, "rb") as f:
        data = f.read()
    attrs, pos = _header(data)
    chans = _channels(attrs["channels"][1])
    comp = attrs["compression"][1][0]
    if comp not in _COMPRESSION:
        raise ExrError("%s: compression %d not supported (none, zips, zip only)" % (path, comp))
    lines_per_chunk = _COMPRESSION[comp][1]
    x0, y0, x1, y1 = struct.unpack("<iiii", attrs["dataWindow"][1])
    w, h = x1 - x0 + 1, y1 - y0 + 1
    chunks = (h + lines_per_chunk - 1) // lines_per_chunk
    offsets = struct.unpack_from("<%dQ" % chunks, data, pos)
    planes = {name: np.zeros((h, w), np.float32) for name, _ in chans}
    line_bytes = sum(_PIXEL[t][1] for _, t in chans) * w
    for off in offsets:
        y, size = struct.unpack_from("<ii", data, off)
        lines = min(lines_per_chunk, y1 - y + 1)
        block = data[off + 8:off + 8 + size]
        if size != lines * line_bytes:  # stored compressed (OpenEXR keeps raw data when smaller)
            block = _unzip(block, lines * line_bytes) if comp != 0 else block
        p = 0
        for ly in range(lines):
            for name, t in chans:
                dtype, nbytes = _PIXEL[t]
                planes[name][y - y0 + ly] = np.frombuffer(block, dtype=dtype, count=w, offset=p).astype(np.float32)
                p += nbytes * w
    return planes


def read_rgb(path):
    """[h, w, 3] float32 linear RGB."""
    c = read_exr(path)
    return np.stack([c["R"], c["G"], c["B"]], axis=-1)


def luminance(rgb):
    """Rec. 709 luminance, as pdfsim_luminance."""
    return 0.2126 * rgb[..., 0] + 0.7152 * rgb[..., 1] + 0.0722 * rgb[..., 2]
