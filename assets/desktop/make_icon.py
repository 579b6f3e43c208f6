#!/usr/bin/env python3
"""Writes Tangible's application icon, drawn by this project: tangible.svg (scalable) and tangible-256.png.

One list of shapes (in a 256 x 256 frame) is written both ways: as SVG elements, and rasterised here (signed
distance of each shape at each pixel centre, one pixel of antialiasing, shapes composited in order) into an
8-bit RGBA PNG written with zlib. No third-party artwork and no image library.

The picture: the modular controller of the paper, three joint modules on a chain of links standing on a base,
on a rounded teal square.

Usage: make_icon.py OUT_DIR   (the committed files are assets/desktop/tangible.svg and tangible-256.png)
"""
import math
import struct
import sys
import zlib
from pathlib import Path

SIZE = 256
BACKGROUND = (0x1F, 0x5F, 0x73)
LINK = (0xE8, 0xEE, 0xF0)
JOINT = (0xF2, 0xB1, 0x34)
AXLE = (0x1F, 0x5F, 0x73)
BASE = (0x0F, 0x3B, 0x48)

# (kind, colour, parameters): "rrect" (x0, y0, x1, y1, radius), "capsule" (x0, y0, x1, y1, half width),
# "circle" (cx, cy, r).
SHAPES = [
    ("rrect", BACKGROUND, (16, 16, 240, 240, 48)),
    ("rrect", BASE, (44, 196, 140, 218, 10)),
    ("capsule", LINK, (92, 190, 92, 150, 14)),
    ("capsule", LINK, (92, 150, 150, 104, 14)),
    ("capsule", LINK, (150, 104, 196, 62, 14)),
    ("circle", JOINT, (92, 150, 24)),
    ("circle", JOINT, (150, 104, 24)),
    ("circle", JOINT, (196, 62, 20)),
    ("circle", AXLE, (92, 150, 8)),
    ("circle", AXLE, (150, 104, 8)),
    ("circle", AXLE, (196, 62, 7)),
]


def hexcolour(c):
    return "#%02x%02x%02x" % c


def svg():
    out = ['<?xml version="1.0" encoding="UTF-8"?>',
           '<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" viewBox="0 0 %d %d">' % ((SIZE,) * 4),
           '  <title>Tangible</title>']
    for kind, colour, p in SHAPES:
        fill = hexcolour(colour)
        if kind == "rrect":
            x0, y0, x1, y1, r = p
            out.append('  <rect x="%g" y="%g" width="%g" height="%g" rx="%g" fill="%s"/>' % (x0, y0, x1 - x0, y1 - y0, r, fill))
        elif kind == "capsule":
            x0, y0, x1, y1, h = p
            out.append('  <line x1="%g" y1="%g" x2="%g" y2="%g" stroke="%s" stroke-width="%g" stroke-linecap="round"/>'
                       % (x0, y0, x1, y1, fill, 2 * h))
        else:
            cx, cy, r = p
            out.append('  <circle cx="%g" cy="%g" r="%g" fill="%s"/>' % (cx, cy, r, fill))
    out.append("</svg>")
    return "\n".join(out) + "\n"


def distance(kind, p, x, y):
    """Signed distance (pixels, negative inside) of (x, y) to the shape."""
    if kind == "rrect":
        x0, y0, x1, y1, r = p
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        hx, hy = (x1 - x0) / 2 - r, (y1 - y0) / 2 - r
        qx, qy = abs(x - cx) - hx, abs(y - cy) - hy
        return math.hypot(max(qx, 0), max(qy, 0)) + min(max(qx, qy), 0) - r
    if kind == "capsule":
        x0, y0, x1, y1, h = p
        dx, dy = x1 - x0, y1 - y0
        t = max(0.0, min(1.0, ((x - x0) * dx + (y - y0) * dy) / (dx * dx + dy * dy)))
        return math.hypot(x - x0 - t * dx, y - y0 - t * dy) - h
    cx, cy, r = p
    return math.hypot(x - cx, y - cy) - r


def png():
    rows = []
    for py in range(SIZE):
        row = bytearray([0])  # filter: none
        for px in range(SIZE):
            x, y = px + 0.5, py + 0.5
            r = g = b = a = 0.0  # premultiplied
            for kind, colour, p in SHAPES:
                cover = max(0.0, min(1.0, 0.5 - distance(kind, p, x, y)))
                if cover > 0:
                    r = colour[0] / 255 * cover + r * (1 - cover)
                    g = colour[1] / 255 * cover + g * (1 - cover)
                    b = colour[2] / 255 * cover + b * (1 - cover)
                    a = cover + a * (1 - cover)
            if a > 0:
                row += bytes([round(255 * r / a), round(255 * g / a), round(255 * b / a), round(255 * a)])
            else:
                row += bytes(4)
        rows.append(bytes(row))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", SIZE, SIZE, 8, 6, 0, 0, 0)  # 8-bit RGBA
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(b"".join(rows), 9)) +
            chunk(b"IEND", b""))


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    (out / "tangible.svg").write_text(svg())
    (out / "tangible-256.png").write_bytes(png())
    return 0


if __name__ == "__main__":
    sys.exit(main())
