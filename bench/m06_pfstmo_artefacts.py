#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Two checks of pfstmo_mantiuk06 -e against mantiuk06 --contrast-equalization that need only the
binaries (bench/results/2026-12-18_mantiuk06_equalization_pfstmo_bug.md).

usage: m06_pfstmo_artefacts.py HDRTONE_BIN WORK_DIR [IMAGE.hdr ...]

1. A flat patch: a 512 x 256 scene (log10 luminance 1.5 sin cos plus noise) with a 128 x 64 patch
   of constant luminance. Every contrast inside is 0, so the equalised contrasts there are 0 and
   the patch should stay flat. Prints the log10 range inside it (a 4-pixel margin left out).
2. No preferred corner: each image and its 180-degree rotation are tone-mapped, the second
   rotated back; prints the mean |difference| of log10 luminance and the worst 32 x 32 block mean.
   The least-squares problem has no preferred corner; pfstmo's equalised b has one term at every
   level's bottom-right corner.
Needs pfsin, pfsout, pfstmo_mantiuk06 and numpy.
"""
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_display import read_pfm  # noqa: E402


def write_pfm(path, img):
    h, w, _ = img.shape
    with open(path, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
        f.write(np.ascontiguousarray(img[::-1].astype("<f4")).tobytes())


def log_lum(path):
    i = read_pfm(path)
    return np.log10(np.maximum(0.2126 * i[..., 0] + 0.7152 * i[..., 1] + 0.0722 * i[..., 2], 1e-12))


def run(hdrtone, src, dst, how):
    if how == "ours":
        subprocess.run([hdrtone, "mantiuk06", src, dst, "--contrast-equalization", "--encode", "linear"],
                       check=True, stdout=subprocess.DEVNULL)
        return
    args = ["pfstmo_mantiuk06"] + (["-e", "0.1"] if how == "pfstmo -e 0.1" else [])
    subprocess.run(f"pfsin '{src}' | {' '.join(args)} 2>/dev/null | pfsout '{dst}'", shell=True, check=True)


HOWS = ["pfstmo -e 0.1", "pfstmo (mapping)", "ours"]


def main(argv):
    hdrtone, work = argv[1], argv[2]
    os.makedirs(work, exist_ok=True)
    h, w = 256, 512
    y, x = np.mgrid[0:h, 0:w]
    logl = 1.5 * np.sin(x / 23.0) * np.cos(y / 17.0) + 0.2 * np.random.default_rng(1).standard_normal((h, w))
    logl[96:160, 192:320] = 0.0
    flat = os.path.join(work, "flat.pfm")
    write_pfm(flat, np.repeat((10.0 ** logl)[..., None], 3, axis=2))
    print("| picture | log10 range in the flat patch |\n|---|---|")
    for how in HOWS:
        out = os.path.join(work, "flat_" + how.split()[0] + str(HOWS.index(how)) + ".pfm")
        run(hdrtone, flat, out, how)
        p = log_lum(out)[100:156, 196:316]
        print(f"| {how} | {p.max() - p.min():.3f} |")
    print("\n| image | picture | mean abs difference | worst 32x32 block |\n|---|---|---|---|")
    for src in [flat] + argv[3:]:
        name = os.path.splitext(os.path.basename(src))[0]
        pfm = os.path.join(work, name + "_in.pfm")
        if src.endswith(".pfm"):
            pfm = src
        else:
            subprocess.run([hdrtone, "convert", src, pfm], check=True, stdout=subprocess.DEVNULL)
        rot = os.path.join(work, name + "_rot.pfm")
        write_pfm(rot, read_pfm(pfm)[::-1, ::-1])
        for how in HOWS:
            tag = str(HOWS.index(how))
            a, b = os.path.join(work, name + "_a" + tag + ".pfm"), os.path.join(work, name + "_b" + tag + ".pfm")
            run(hdrtone, pfm, a, how)
            run(hdrtone, rot, b, how)
            d = log_lum(a) - log_lum(b)[::-1, ::-1]
            hh, ww = (d.shape[0] // 32) * 32, (d.shape[1] // 32) * 32
            blocks = d[:hh, :ww].reshape(hh // 32, 32, ww // 32, 32).mean(axis=(1, 3))
            print(f"| {name} | {how} | {np.abs(d).mean():.3f} | {np.abs(blocks).max():.3f} |")


if __name__ == "__main__":
    main(sys.argv)
