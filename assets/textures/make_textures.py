#!/usr/bin/env python3
"""Writes the layer textures the presets read (ramps, MatCaps, parameter maps) as 8-bit RGBA
PNGs next to this script: `python3 assets/textures/make_textures.py`. Texels are stored as
the BADF reads them — display-referred sRGB colours, maps as data — and the crate loads them
without sRGB decoding. Standard library only."""

import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def png(name, w, h, texel):
    """Writes `name` (w × h) from texel(x, y) -> (r, g, b, a) in 0..=255."""
    raw = b"".join(
        b"\x00" + bytes(c for x in range(w) for c in texel(x, y)) for y in range(h)
    )

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    header = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
    data += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    path = os.path.join(HERE, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)


def clamp(x):
    return max(0, min(255, int(round(x))))


def toon_bands(x, y):
    """Four painted bands over u in [0, 180 deg]: lit, mid, shade, core shadow (x = u / pi)."""
    bands = [(255, 244, 214), (236, 178, 128), (168, 104, 112), (86, 58, 96)]
    b = bands[min(3, x * 4 // 16)]
    return (*b, 255)


def xtoon_orientation(x, y):
    """X-Toon's orientation axis: rows from the silhouette (y = 0, flat and dark) to the
    facing surface (y = 1, a full tone scale)."""
    t = x / 31.0
    s = y / 15.0
    light = (1.0 - t) ** (0.6 + 1.4 * s)
    warm = (250 * light + 40 * (1 - light), 200 * light + 40 * (1 - light), 150 * light + 90 * (1 - light))
    flat = (70, 60, 110)
    return tuple(clamp(flat[k] + (warm[k] - flat[k]) * (0.25 + 0.75 * s)) for k in range(3)) + (255,)


def matcap_clay(x, y, n=64):
    """A lit-sphere of warm clay: a key light from the upper left, a cool rim."""
    px, py = (x + 0.5) / n * 2 - 1, (y + 0.5) / n * 2 - 1
    r2 = px * px + py * py
    if r2 > 1:
        px, py = px / math.sqrt(r2), py / math.sqrt(r2)
        r2 = 1.0
    nz = math.sqrt(max(0.0, 1 - r2))
    nx, ny = px, -py
    lx, ly, lz = -0.5, 0.6, 0.62
    d = max(0.0, nx * lx + ny * ly + nz * lz)
    rim = (1 - nz) ** 3
    spec = max(0.0, d) ** 24
    c = [90 + 160 * d + 80 * spec, 60 + 130 * d + 80 * spec, 55 + 100 * d + 80 * spec]
    c = [c[0] + 40 * rim, c[1] + 70 * rim, c[2] + 120 * rim]
    return tuple(clamp(v) for v in c) + (255,)


def brush_shift(x, y, w=64, h=32):
    """A hand-painted-like shift map: soft blobs above and below 0.5 (m = 0.5 leaves u)."""
    u, v = x / w, y / h
    m = 0.5 + 0.35 * math.sin(2 * math.pi * 3 * u) * math.sin(math.pi * 2 * v + 0.7)
    return (clamp(255 * m), clamp(255 * m), clamp(255 * m), 255)


def face_shadow(x, y, w=128, h=64):
    """A face shadow's thresholds (an SDF face map, painted for light from the face's right):
    m is the light's angle / 180 deg at which the painted shadow edge reaches a texel. On a UV
    sphere with its poles on +-Y the face (+Z) is at u = 0.75 and its right (-X) at u = 0.5:
    the edge sweeps across from the right cheek to the left, bowing around a nose-like bump."""
    u, v = (x + 0.5) / w, (y + 0.5) / h
    across = (0.75 - u) * 2.0  # -0.5 .. 1.5 across the face, 0 at its centre, 1 at its right
    nose = 0.12 * math.exp(-(((u - 0.75) / 0.03) ** 2 + ((v - 0.5) / 0.08) ** 2))
    m = 0.3 + 0.55 * across + 0.04 * math.sin(2 * math.pi * v * 2) + nose
    m = max(0.0, min(1.0, m))
    return (clamp(255 * m), clamp(255 * m), clamp(255 * m), 255)


if __name__ == "__main__":
    png("ramps/toon_bands.png", 16, 1, toon_bands)
    png("ramps/xtoon_orientation.png", 32, 16, xtoon_orientation)
    png("matcaps/clay.png", 64, 64, matcap_clay)
    png("maps/brush_shift.png", 64, 32, brush_shift)
    png("maps/face_shadow.png", 128, 64, face_shadow)
