#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""PSNR of two display-linear results brought to the same display scale.

usage: compare_display.py REF.pfm OURS.pfm [--png SIDE_BY_SIDE.png] [--encoded]
Each image is divided by its own 99.5th-percentile luminance (Rec.709 Y), clipped to [0, 1]
and encoded with gamma 2.2; the PSNR (peak 1) is over R, G, B. Non-finite reference pixels
(pfstmo writes NaN) are counted, reported and skipped. --png writes REF | OURS side by side
(8-bit, the same display encoding) for looking at. --encoded: both are already display-encoded
values in [0, 1] (e.g. 8-bit PNGs converted to PFM): no normalisation and no gamma.
"""
import sys
import zlib
import struct

import numpy as np


def read_pfm(path):
    with open(path, "rb") as f:
        data = f.read()
    parts = data.split(b"\n", 3)
    channels = 3 if parts[0].strip() == b"PF" else 1
    w, h = map(int, parts[1].split())
    dtype = "<f4" if float(parts[2]) < 0 else ">f4"
    img = np.frombuffer(parts[3], dtype=dtype, count=w * h * channels).astype(np.float64)
    img = img.reshape(h, w, channels)[::-1]
    return np.repeat(img, 3, axis=2) if channels == 1 else img


def display(img, valid):
    y = 0.2126 * img[..., 0] + 0.7152 * img[..., 1] + 0.0722 * img[..., 2]
    p = np.percentile(y[valid], 99.5)
    return np.clip(np.nan_to_num(img / p, nan=0.0, posinf=1.0, neginf=0.0), 0, 1) ** (1 / 2.2)


def write_png(path, rgb):
    h, w, _ = rgb.shape
    raw = b"".join(b"\0" + rgb[y].astype(np.uint8).tobytes() for y in range(h))
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def main():
    ref, ours = read_pfm(sys.argv[1]), read_pfm(sys.argv[2])
    if ref.shape != ours.shape:
        sys.exit(f"size mismatch {ref.shape} vs {ours.shape}")
    valid = np.all(np.isfinite(ref), axis=2)
    bad = int((~valid).sum())
    ours_bad = int((~np.all(np.isfinite(ours), axis=2)).sum())
    if "--encoded" in sys.argv:
        a, b = np.clip(np.nan_to_num(ref), 0, 1), np.clip(ours, 0, 1)
    else:
        a, b = display(ref, valid), display(ours, np.all(np.isfinite(ours), axis=2))
    mse = np.mean((a[valid] - b[valid]) ** 2)
    psnr = 10 * np.log10(1 / mse) if mse > 0 else float("inf")
    print(f"PSNR {psnr:.2f} dB (reference non-finite pixels: {bad}, ours: {ours_bad})")
    if "--png" in sys.argv:
        side = np.concatenate([a, b], axis=1)
        write_png(sys.argv[sys.argv.index("--png") + 1], np.round(side * 255))


if __name__ == "__main__":
    main()
