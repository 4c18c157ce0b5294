#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""PSNR between a reference PFM (pfstools output) and an hdrtone HDR PPM (P3/P6 with #MAX=).

usage: compare_images.py REF.pfm OURS.ppm [--ref-transform srgb-encode] [--peak 1] [--affine]
--affine also reports the PSNR after the best fit ours * alpha + beta (least squares), which
separates a different normalisation (an offset and a scale) from differences in the curve.
Pixels where the reference has a non-finite value (pfstmo writes NaN where the luminance is
0) are skipped and counted. Values are compared as they are (no clamping) over R, G, B.
"""
import re
import sys

import numpy as np


def read_pfm(path):
    with open(path, "rb") as f:
        data = f.read()
    # header: "PF\n<w> <h>\n<scale>\n"
    parts = data.split(b"\n", 3)
    magic, size, scale, body = parts[0].strip(), parts[1], parts[2], parts[3]
    channels = 3 if magic == b"PF" else 1
    w, h = map(int, size.split())
    scale = float(scale)
    dtype = "<f4" if scale < 0 else ">f4"
    img = np.frombuffer(body, dtype=dtype, count=w * h * channels).astype(np.float64)
    img = img.reshape(h, w, channels)[::-1]  # PFM rows go bottom to top
    if channels == 1:
        img = np.repeat(img, 3, axis=2)
    return img


def read_hdr_ppm(path):
    with open(path, "rb") as f:
        data = f.read()
    magic = data[:2]
    maxv = None
    tokens = []
    pos = 2
    # header tokens with comments; #MAX= gives the scale
    while len(tokens) < 3:
        m = re.compile(rb"\s*(#[^\n]*\n|[^\s#]+)").match(data, pos)
        tok = m.group(1)
        pos = m.end()
        if tok.startswith(b"#"):
            if tok.startswith(b"#MAX="):
                maxv = float(tok[5:])
            continue
        tokens.append(int(tok))
    w, h, c = tokens
    if maxv is None:
        maxv = 1.0
    if magic == b"P3":
        vals = np.array(data[pos:].split(), dtype=np.float64)
    else:
        body = data[pos + 1:]
        vals = np.frombuffer(body, dtype=">u2" if c > 255 else "u1", count=w * h * 3).astype(np.float64)
    return vals[: w * h * 3].reshape(h, w, 3) * (maxv / c)


def encode_srgb(v):
    v = np.clip(v, 0, None)
    return np.where(v <= 0.0031308, 12.92 * v, 1.055 * np.power(v, 1 / 2.4) - 0.055)


def main(argv):
    ref_path, ours_path = argv[1], argv[2]
    transform = None
    peak = 1.0
    affine = False
    rest = argv[3:]
    while rest:
        if rest[0] == "--ref-transform":
            transform = rest[1]
            rest = rest[2:]
        elif rest[0] == "--affine":
            affine = True
            rest = rest[1:]
        elif rest[0] == "--peak":
            peak = float(rest[1])
            rest = rest[2:]
        else:
            raise SystemExit("unknown option " + rest[0])
    ref = read_pfm(ref_path)
    ours = read_hdr_ppm(ours_path)
    if ref.shape != ours.shape:
        raise SystemExit(f"size mismatch: reference {ref.shape}, ours {ours.shape}")
    if transform == "srgb-encode":
        ref = encode_srgb(ref)
    finite = np.all(np.isfinite(ref), axis=2)
    skipped = int((~finite).sum())
    d = (ref - ours)[finite]
    mse = float(np.mean(d * d))
    psnr = float("inf") if mse == 0 else 10 * np.log10(peak * peak / mse)
    if affine:
        x = ours[finite].ravel()
        y = ref[finite].ravel()
        alpha, beta = np.polyfit(x, y, 1)
        e = y - (alpha * x + beta)
        fit_psnr = 10 * np.log10(peak * peak / float(np.mean(e * e)))
        print(f"after ours * {alpha:.5f} + {beta:.5f}: PSNR {fit_psnr:.2f} dB; as is: ", end="")
    print(f"PSNR {psnr:.2f} dB  max|diff| {np.abs(d).max():.3g}  skipped {skipped} non-finite reference pixels "
          f"of {finite.size}  (reference max {np.nanmax(ref):.4g}, ours max {ours.max():.4g})")


if __name__ == "__main__":
    main(sys.argv)
