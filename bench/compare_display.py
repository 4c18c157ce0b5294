#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""PSNR of two tone-mapped PFMs brought to the same display scale.

usage: compare_display.py A.pfm B.pfm [--ref-transform srgb-encode] [--png OUT.png] [--raw]
Each image is divided by its own 99.5th-percentile Rec.709 luminance, clipped to [0, 1] and
encoded with gamma 2.2; the PSNR (peak 1) over R, G, B is printed. The transform, when given,
applies to A first. --png writes A | B side by side (8-bit, display scale) for a visual check.
--bands also prints the PSNR of the top eighth, the middle half and the bottom eighth of the rows
(where a wrap-around border, as in pfstmo's ferradans11, shows up).
--raw compares the values as they are (clipped to [0, 1]), for two final 8-bit images.
Non-finite values (pfstmo writes NaN where the luminance is 0) count as 0.
"""
import sys
import zlib
import struct

import numpy as np


def read_pfm(path):
    with open(path, "rb") as f:
        data = f.read()
    parts = data.split(b"\n", 3)
    magic, size, scale, body = parts[0].strip(), parts[1], parts[2], parts[3]
    channels = 3 if magic == b"PF" else 1
    w, h = map(int, size.split())
    dtype = "<f4" if float(scale) < 0 else ">f4"
    img = np.frombuffer(body, dtype=dtype, count=w * h * channels).astype(np.float64)
    img = img.reshape(h, w, channels)[::-1]
    if channels == 1:
        img = np.repeat(img, 3, axis=2)
    return np.nan_to_num(img, nan=0.0, posinf=0.0, neginf=0.0)


def display(img):
    lum = 0.2126 * img[..., 0] + 0.7152 * img[..., 1] + 0.0722 * img[..., 2]
    p = np.percentile(lum, 99.5)
    return np.power(np.clip(img / max(p, 1e-30), 0, 1), 1 / 2.2)


def write_png(path, rgb):
    h, w, _ = rgb.shape
    raw = b"".join(b"\0" + rgb[y].tobytes() for y in range(h))
    def chunk(t, d):
        c = struct.pack(">I", len(d)) + t + d
        return c + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")
    open(path, "wb").write(png)


def main(argv):
    a, b = read_pfm(argv[1]), read_pfm(argv[2])
    rest = argv[3:]
    png = None
    raw = False
    bands = False
    while rest:
        if rest[0] == "--ref-transform":
            v = np.clip(a, 0, None)
            if rest[1] == "srgb-encode":
                a = np.where(v <= 0.0031308, 12.92 * v, 1.055 * np.power(v, 1 / 2.4) - 0.055)
            rest = rest[2:]
        elif rest[0] == "--bands":
            bands = True
            rest = rest[1:]
        elif rest[0] == "--raw":
            raw = True
            rest = rest[1:]
        elif rest[0] == "--png":
            png = rest[1]
            rest = rest[2:]
        else:
            raise SystemExit("unknown option " + rest[0])
    if a.shape != b.shape:
        raise SystemExit(f"size differs: {a.shape} vs {b.shape}")
    da, db = (np.clip(a, 0, 1), np.clip(b, 0, 1)) if raw else (display(a), display(b))
    psnr = lambda d: 10 * np.log10(1 / max(np.mean(d), 1e-20))
    line = f"PSNR {psnr((da - db) ** 2):.2f} dB"
    if bands:
        h = da.shape[0]
        parts = [(0, h // 8, "top"), (h // 4, 3 * h // 4, "middle"), (7 * h // 8, h, "bottom")]
        line += " (" + ", ".join(f"{n} {psnr((da[a:b] - db[a:b]) ** 2):.1f}" for a, b, n in parts) + ")"
    print(line)
    if png:
        write_png(png, (np.concatenate([da, db], axis=1) * 255 + 0.5).astype(np.uint8))


if __name__ == "__main__":
    main(sys.argv)
