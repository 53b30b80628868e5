#!/usr/bin/env python3
"""Read Umbra table files (.utab) with numpy.  The format is docs/table-format.md.

As a module:

    import umbra_table
    t = umbra_table.read("tables/x.utab")
    t.kind, t.az_deg, t.el_deg        # axes in degrees (also t.az_rad, t.el_rad)
    t.channels                        # [(name, unit), ...]
    t.values[iel, iaz, ich]           # float64; a part holds values[d - d0, ich]
    t.channel("Fx")                   # [n_el, n_az] array of one channel
    t.r_ref_m, t.provenance           # torque reference point (m), dict of strings

From the shell:

    python3 tools/umbra_table.py x.utab            # summary
    python3 tools/umbra_table.py x.utab --values   # sizes, axes and payload, one %.17g per line

The reader refuses what the C reader refuses (wrong magic, newer major version,
truncation, CRC-32 mismatch, NaN, non-monotonic axes) with a ValueError naming
the file and the byte offset.
"""
import struct
import sys
import zlib

import numpy as np

MAGIC = b"\x89UTB\r\n\x1a\n"
MAJOR = 1
HDR_FIXED = 120
NAME_LEN, UNIT_LEN, KIND_LEN = 32, 16, 16


class Table:
    """A table file's contents (see the module docstring)."""

    def channel(self, name):
        names = [c[0] for c in self.channels]
        if name not in names:
            raise KeyError(f"{self.path}: no channel {name!r} (channels: {' '.join(names)})")
        if self.part_count != 1:
            raise ValueError(f"{self.path}: part {self.part_index + 1} of {self.part_count}; merge first")
        return self.values[:, :, names.index(name)]


def _cstr(b):
    return b.split(b"\0", 1)[0].decode("utf-8")


def read(path):
    """Read and check a table file; returns a Table."""
    with open(path, "rb") as f:
        b = f.read()

    def bad(offset, what):
        raise ValueError(f"{path}: offset {offset}: {what}")

    if b[:8] != MAGIC:
        bad(0, "wrong magic bytes, not an Umbra table (or damaged by a text-mode transfer)")
    if len(b) < HDR_FIXED:
        bad(len(b), "file truncated in the header")
    major, minor, hlen, plen = struct.unpack_from("<HHIQ", b, 8)
    if major != MAJOR:
        bad(8, f"format version {major}.{minor} is not supported (reader {MAJOR}.x)")
    total = hlen + plen + 4
    if len(b) < total:
        bad(len(b), f"file truncated ({len(b)} bytes, the header announces {total})")
    if len(b) > total:
        bad(total, "unexpected bytes after the CRC")
    (crc,) = struct.unpack_from("<I", b, hlen + plen)
    if zlib.crc32(b[: hlen + plen]) & 0xFFFFFFFF != crc:
        bad(hlen + plen, "CRC-32 mismatch: the file is damaged")

    t = Table()
    t.path = path
    t.version = (major, minor)
    n_az, n_el, n_ch, t.part_index, t.part_count, n_prov, t.d0, t.d1 = struct.unpack_from("<IIIIIIQQ", b, 24)
    t.kind = _cstr(b[64:64 + KIND_LEN])
    t.r_ref_m = np.array(struct.unpack_from("<3d", b, 80))
    t.speed_ratio, t.temp_ratio = struct.unpack_from("<2d", b, 104)
    p = HDR_FIXED
    t.az_rad = np.frombuffer(b, "<f8", n_az, p).copy()
    p += 8 * n_az
    t.el_rad = np.frombuffer(b, "<f8", n_el, p).copy()
    p += 8 * n_el
    for name, v in (("azimuth", t.az_rad), ("elevation", t.el_rad)):
        d = np.diff(v)
        if not np.all(np.isfinite(v)) or np.any(d <= 0):
            i = int(np.argmax(~(d > 0))) + 1 if d.size else 0
            bad(HDR_FIXED + 8 * (i + (n_az if name == "elevation" else 0)),
                f"{name} axis not finite and strictly increasing")
    t.az_deg, t.el_deg = np.degrees(t.az_rad), np.degrees(t.el_rad)
    t.channels = []
    for _ in range(n_ch):
        t.channels.append((_cstr(b[p:p + NAME_LEN]), _cstr(b[p + NAME_LEN:p + NAME_LEN + UNIT_LEN])))
        p += NAME_LEN + UNIT_LEN
    t.provenance = {}
    for _ in range(n_prov):
        (kl,) = struct.unpack_from("<I", b, p)
        key = b[p + 4:p + 4 + kl].decode("utf-8")
        p += 4 + kl
        (vl,) = struct.unpack_from("<I", b, p)
        t.provenance[key] = b[p + 4:p + 4 + vl].decode("utf-8")
        p += 4 + vl
    vals = np.frombuffer(b, "<f8", plen // 8, hlen).copy()
    if not np.all(np.isfinite(vals)):
        k = int(np.argmax(~np.isfinite(vals)))
        bad(hlen + 8 * k, f"payload value {k} is NaN or infinite")
    if t.part_count == 1:
        t.values = vals.reshape(n_el, n_az, n_ch)
    else:
        t.values = vals.reshape(t.d1 - t.d0, n_ch)
    return t


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    try:
        t = read(argv[1])
    except (OSError, ValueError) as e:
        print(f"umbra_table.py: {e}", file=sys.stderr)
        return 2
    if "--values" in argv[2:]:
        print(len(t.az_rad), len(t.el_rad), len(t.channels))
        for v in np.concatenate([t.az_rad, t.el_rad, t.values.ravel()]):
            print(f"{v:.17g}")
        return 0
    print(f"{t.path}: {t.kind} table, format {t.version[0]}.{t.version[1]}")
    print(f"azimuth   {len(t.az_deg)} nodes {t.az_deg[0]:g} .. {t.az_deg[-1]:g} deg")
    print(f"elevation {len(t.el_deg)} nodes {t.el_deg[0]:g} .. {t.el_deg[-1]:g} deg")
    print("channels  " + " ".join(f"{n} [{u}]" for n, u in t.channels))
    print(f"reference point {t.r_ref_m} m; part {t.part_index + 1} of {t.part_count}")
    for k, v in t.provenance.items():
        print(f"  {k}: {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
