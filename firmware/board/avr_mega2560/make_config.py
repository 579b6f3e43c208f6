#!/usr/bin/env python3
"""EEPROM image (Intel HEX) of one DIY part: its tg_part_config (firmware/part/tg_part.h), as the AVR
lays it out (packed, little endian): id (4), part kind, subtype, colour r g b, firmware major, minor,
outlet count, then 5 outlet rotations w x y z as int16 Q14.

  make_config.py --kit assets/kits/diy.json --part joint -o j1.hex        (a joint, random id)
  make_config.py --kit assets/kits/diy.json --part Y --id 1d1a0002 -o s1.hex
  avrdude -p m2560 -c wiring -P /dev/ttyUSB0 -b 115200 -U eeprom:w:j1.hex:i

Outlet rotation of a splitter outlet (core/device/kit.h): the shortest rotation taking +x to the outlet
direction, then the outlet's twist about its own axis."""
import argparse
import json
import math
import os
import struct
import sys


def outlet_quaternion(direction, twist_deg):
    n = math.sqrt(sum(c * c for c in direction))
    d = [c / n for c in direction]
    if d[0] < -1.0 + 1e-12:  # +x -> -x: half a turn about y
        align = (0.0, 0.0, 1.0, 0.0)
    else:  # q = (1 + x.d, x cross d), normalised
        w, x, y, z = 1.0 + d[0], 0.0, -d[2], d[1]
        m = math.sqrt(w * w + x * x + y * y + z * z)
        align = (w / m, x / m, y / m, z / m)
    t = math.radians(twist_deg) / 2.0
    tw = (math.cos(t), math.sin(t), 0.0, 0.0)
    a, b = align, tw  # Hamilton product a * b
    return (a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0])


def intel_hex(data):
    lines = []
    for off in range(0, len(data), 16):
        chunk = data[off:off + 16]
        rec = bytes([len(chunk), off >> 8, off & 0xFF, 0]) + chunk
        lines.append(":" + rec.hex().upper() + "%02X" % ((-sum(rec)) & 0xFF))
    lines.append(":00000001FF")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--kit", required=True)
    ap.add_argument("--part", required=True, help="joint, or a splitter type name of the kit")
    ap.add_argument("--id", help="part id, hex (default: random)")
    ap.add_argument("--colour", default="255,140,0", help="r,g,b")
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    kit = json.load(open(a.kit))
    part_id = int(a.id, 16) if a.id else struct.unpack("<I", os.urandom(4))[0]
    if part_id in (0, 0xFFFFFFFF):
        sys.exit("make_config.py: id must not be 0 or ffffffff")
    colour = [int(c) for c in a.colour.split(",")]
    if a.part == "joint":
        kind, subtype, outlets = 1, 0xFF, [(1.0, 0.0, 0.0, 0.0)]
    else:
        names = [s["name"] for s in kit.get("splitters", [])]
        if a.part not in names:
            sys.exit("make_config.py: %s: no splitter type %r (has %s)" % (a.kit, a.part, ", ".join(names)))
        t = kit["splitters"][names.index(a.part)]
        if len(t["outlets"]) > 3:
            sys.exit("make_config.py: %s has %d outlets; the DIY board has 3" % (a.part, len(t["outlets"])))
        kind, subtype = 2, names.index(a.part)
        outlets = [outlet_quaternion(o["direction"], o.get("twist_deg", 0.0)) for o in t["outlets"]]
    data = struct.pack("<I", part_id) + bytes([kind, subtype] + colour + [1, 0, len(outlets)])
    for k in range(5):
        q = outlets[k] if k < len(outlets) else (1.0, 0.0, 0.0, 0.0)
        data += struct.pack("<4h", *[max(-32768, min(32767, round(v * 16384))) for v in q])
    assert len(data) == 52
    open(a.output, "w").write(intel_hex(data))
    print("%s: %s id %08x" % (a.output, a.part, part_id))


if __name__ == "__main__":
    main()
