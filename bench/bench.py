# SPDX-License-Identifier: MIT
"""Runs hdrtone and the reference tools side by side; bench/run.sh calls this after building.

Every job is a whole process (or a shell pipeline) from file to file, timed by wall clock here
and by /usr/bin/time (%M peak resident memory of the largest process, %U + %S CPU). Runs
alternate between the tools of a job; the table shows medians. For pipelines (pfsin | pfstmo |
pfsout) the peak is that of the largest process, a lower bound of the pipeline's total.
"""
import argparse
import datetime
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

P = argparse.ArgumentParser()
P.add_argument("--bin", required=True)
P.add_argument("--data", required=True)
P.add_argument("--work", required=True)
P.add_argument("--results", required=True)
P.add_argument("--runs", type=int, default=3)
P.add_argument("--quick", action="store_true", help="skip the 32 and 100 MP inputs")
P.add_argument("--only", default="", help="run only jobs whose title contains this")
A = P.parse_args()

BIN, WORK = A.bin, A.work
HT = os.path.join(BIN, "hdrtone")
IM = "/usr/bin/convert-im6.q16"  # ImageMagick itself (a `convert` earlier on PATH may wrap it)
PY = "/usr/bin/python3"
ENV = dict(os.environ, QT_QPA_PLATFORM="offscreen")
os.makedirs(WORK, exist_ok=True)
OUT = os.path.join(WORK, "out")
os.makedirs(OUT, exist_ok=True)
LOG = []
NOTES = []


def w(name):
    return os.path.join(WORK, name)


def o(name):
    return os.path.join(OUT, name)


def sh(cmd):
    subprocess.run(cmd, shell=True, check=True, env=ENV)


def once(cmd):
    with tempfile.NamedTemporaryFile("r", suffix=".time") as tf:
        t0 = time.perf_counter()
        r = subprocess.run(["/usr/bin/time", "-f", "%M %U %S", "-o", tf.name, "sh", "-c", cmd],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=ENV)
        wall = time.perf_counter() - t0
        fields = tf.read().split()
    if r.returncode != 0:
        print(f"FAILED ({r.returncode}): {cmd}\n{r.stderr.decode(errors='replace')[-600:]}",
              file=sys.stderr)
        return None
    return wall, int(fields[-3]) / 1024.0, float(fields[-2]) + float(fields[-1])


def cv(code):
    """An OpenCV job as a python3 -c command (the import is part of the process cost)."""
    return f"{PY} -c \"import cv2, numpy as np; {code}\""


def job(title, entries):
    """entries: (tool, input label, command, base) with base the index of the hdrtone entry
    it is compared with (None for hdrtone rows)."""
    if A.only and A.only not in title:
        return
    print(f"== {title}", file=sys.stderr, flush=True)
    samples = [[] for _ in entries]
    for _ in range(A.runs):
        for k, (_, _, cmd, _) in enumerate(entries):
            r = once(cmd)
            if r:
                samples[k].append(r)
    rows = []
    for k, (tool, inp, cmd, base) in enumerate(entries):
        s = samples[k]
        if not s:
            rows.append((tool, inp, None, None, None, base))
            continue
        rows.append((tool, inp, statistics.median(x[0] for x in s), max(x[1] for x in s),
                     statistics.median(x[2] for x in s), base))
    LOG.append((title, rows))


def fmt_rows():
    lines = ["| job | tool | input | median wall s | median CPU s | peak MB | reference / hdrtone (wall) | "
             "hdrtone peak <= reference peak |", "|---|---|---|---|---|---|---|---|"]
    for title, rows in LOG:
        for tool, inp, wall, peak, cpu, base in rows:
            if wall is None:
                lines.append(f"| {title} | {tool} | {inp} | failed | | | | |")
                continue
            ratio = mem = ""
            if base is not None and rows[base][2]:
                ratio = f"{wall / rows[base][2]:.1f}x"
                mem = "yes" if rows[base][3] <= peak else f"no ({rows[base][3]:.0f} MB)"
            lines.append(f"| {title} | {tool} | {inp} | {wall:.3f} | {cpu:.3f} | {peak:.0f} | {ratio} | {mem} |")
    return "\n".join(lines)


def prepare():
    src = os.path.join(A.data, "ppm", "mpi_atrium_3.ppm")
    if not os.path.exists(w("atrium.pfm")):
        sh(f"{HT} convert {src} {w('atrium.pfm')}")
    sizes = [("8mp", 4096, 2048)]
    if not A.quick:
        sizes += [("32mp", 8192, 4096), ("100mp", 14000, 7168)]
    for name, width, height in sizes:
        pfm = w(f"atrium_{name}.pfm")
        if not os.path.exists(pfm):
            sh(f"{HT} tile {w('atrium.pfm')} {pfm} --width {width} --height {height}")
        for ext in ("ppm", "hdr"):
            if not os.path.exists(w(f"atrium_{name}.{ext}")):
                sh(f"{HT} convert {pfm} {w(f'atrium_{name}.{ext}')}")
    # Standard P3 (16 bit, no #MAX) for tools that cannot read the assignment's extension.
    std = w("atrium_8mp_std.ppm")
    if not os.path.exists(std):
        sh(f"{HT} convert {w('atrium_8mp.pfm')} {w('tmp16.ppm')} --resolution 65535")
        with open(w("tmp16.ppm"), "rb") as f, open(std, "wb") as g:
            for _ in range(4):
                line = f.readline()
                if not line.startswith(b"#MAX="):
                    g.write(line)
            shutil.copyfileobj(f, g, 1 << 24)
        os.remove(w("tmp16.ppm"))


def micro():
    text = []
    io = os.path.join(BIN, "hdrtone_io_bench")
    tmo = os.path.join(BIN, "hdrtone_tmo_bench")
    sizes = ["8mp"] if A.quick else ["8mp", "32mp"]
    for s in sizes:
        if A.only and A.only not in "micro":
            break
        print(f"== micro {s}", file=sys.stderr, flush=True)
        text.append(f"\n### In-memory I/O, atrium tiled to {s} (median of {5 if s == '8mp' else 3})\n")
        text.append(subprocess.run([io, w(f"atrium_{s}.pfm"), OUT, "5" if s == "8mp" else "3"], check=True,
                                   capture_output=True, text=True).stdout)
    if not A.only or A.only in "micro":
        text.append("\n### Operators in memory, atrium tiled to 8mp (median of 5; tone_map() with "
                    "default parameters and the --encode step)\n")
        text.append(subprocess.run([tmo, w("atrium_8mp.pfm"), "5"], check=True, capture_output=True,
                                   text=True).stdout)
    return "".join(text)


def io_jobs():
    std = w("atrium_8mp_std.ppm")
    pfm, hdr, ppm = w("atrium_8mp.pfm"), w("atrium_8mp.hdr"), w("atrium_8mp.ppm")
    job("read standard P3 (decode only)", [
        ("hdrtone info", "8mp P3 16-bit", f"{HT} info {std}", None),
        ("pfsinppm", "8mp P3 16-bit", f"pfsinppm {std} > /dev/null", 0),
        ("ImageMagick", "8mp P3 16-bit", f"{IM} {std} null:", 0),
        ("netpbm ppmtoppm", "8mp P3 16-bit", f"ppmtoppm < {std} > /dev/null", 0),
        ("OpenCV imread", "8mp P3 16-bit", cv(f"cv2.imread('{std}', cv2.IMREAD_UNCHANGED)"), 0),
    ])
    job("read HDR P3 (#MAX=, c=2^30; decode only)", [
        ("hdrtone info", "8mp HDR P3", f"{HT} info {ppm}", None),
    ] + ([] if A.quick else [
        ("hdrtone info", "32mp HDR P3", f"{HT} info {w('atrium_32mp.ppm')}", None),
        ("hdrtone info", "100mp HDR P3", f"{HT} info {w('atrium_100mp.ppm')}", None),
    ]))
    job("PFM -> HDR P3 (write P3)", [
        ("hdrtone convert", "8mp PFM", f"{HT} convert {pfm} {o('p3.ppm')}", None),
        ("ImageMagick -compress none", "8mp PFM", f"{IM} {pfm} -compress none {o('p3_im.ppm')}", 0),
    ])
    job("standard P3 -> PFM", [
        ("hdrtone convert", "8mp P3 16-bit", f"{HT} convert {std} {o('a.pfm')}", None),
        ("pfsinppm | pfsoutpfm", "8mp P3 16-bit", f"pfsinppm {std} | pfsoutpfm {o('a_pfs.pfm')}", 0),
        ("ImageMagick", "8mp P3 16-bit", f"{IM} {std} {o('a_im.pfm')}", 0),
    ])
    job("PFM -> RGBE", [
        ("hdrtone convert", "8mp PFM", f"{HT} convert {pfm} {o('b.hdr')}", None),
        ("pfsinpfm | pfsoutrgbe", "8mp PFM", f"pfsinpfm {pfm} | pfsoutrgbe {o('b_pfs.hdr')}", 0),
        ("ImageMagick", "8mp PFM", f"{IM} {pfm} {o('b_im.hdr')}", 0),
        ("OpenCV", "8mp PFM", cv(f"cv2.imwrite('{o('b_cv.hdr')}', cv2.imread('{pfm}', -1))"), 0),
    ])
    job("RGBE -> PFM", [
        ("hdrtone convert", "8mp RGBE", f"{HT} convert {hdr} {o('c.pfm')}", None),
        ("pfsinrgbe | pfsoutpfm", "8mp RGBE", f"pfsinrgbe {hdr} | pfsoutpfm {o('c_pfs.pfm')}", 0),
        ("ImageMagick", "8mp RGBE", f"{IM} {hdr} {o('c_im.pfm')}", 0),
        ("OpenCV", "8mp RGBE", cv(f"cv2.imwrite('{o('c_cv.pfm')}', cv2.imread('{hdr}', -1))"), 0),
    ])
    if not A.quick:
        job("PFM -> PFM (large)", [
            ("hdrtone convert", "32mp PFM", f"{HT} convert {w('atrium_32mp.pfm')} {o('d32.pfm')}", None),
            ("hdrtone convert", "100mp PFM", f"{HT} convert {w('atrium_100mp.pfm')} {o('d100.pfm')}", None),
        ])


def png_jobs():
    """PNG encoding of an 8-bit image (the clamp result of the 8 MP input), and the sizes."""
    src = w("ldr_8mp.ppm")
    if not os.path.exists(src):
        sh(f"{HT} reinhard02 {w('atrium_8mp.pfm')} {src} --binary")
    outs = {"hdrtone": o("e.png"), "ImageMagick": o("e_im.png"), "pnmtopng": o("e_pnm.png"),
            "OpenCV": o("e_cv.png")}
    job("8-bit P6 -> PNG (encode)", [
        ("hdrtone convert", "8mp P6", f"{HT} convert {src} {outs['hdrtone']}", None),
        ("ImageMagick", "8mp P6", f"{IM} {src} {outs['ImageMagick']}", 0),
        ("netpbm pnmtopng", "8mp P6", f"pnmtopng {src} > {outs['pnmtopng']}", 0),
        ("OpenCV imwrite", "8mp P6", cv(f"cv2.imwrite('{outs['OpenCV']}', cv2.imread('{src}', -1))"), 0),
    ])
    if LOG and LOG[-1][0].startswith("8-bit P6"):
        sizes = ", ".join(f"{k} {os.path.getsize(v) / 1e6:.1f} MB" for k, v in outs.items()
                          if os.path.exists(v))
        NOTES.append(f"PNG sizes of the 8 MP encode job: {sizes} (P6 input "
                     f"{os.path.getsize(src) / 1e6:.1f} MB).")


def pfs(pfm, tmo, gamma=True):
    g = " | pfsgamma -g 2.2" if gamma else ""
    return f"pfsinpfm {pfm} | {tmo}{g} | pfsoutppm {o('pfs.ppm')}"


def lhdr(hdr, args):
    return f"luminance-hdr-cli -l {hdr} {args} -G 2.2 -o {o('lhdr.jpg')}"


def operator_jobs():
    pfm, hdr = w("atrium_8mp.pfm"), w("atrium_8mp.hdr")
    img = "img = cv2.imread('%s', -1)" % pfm
    out_cv = o("cv.ppm")

    def ht(op, extra="", src=pfm):
        return f"{HT} {op} {src} {o(op + '.ppm')} --binary {extra}"

    job("clamp", [
        ("hdrtone clamp", "8mp PFM", ht("clamp"), None),
        ("ImageMagick (Q16 clamps on read)", "8mp PFM", f"{IM} {pfm} -depth 8 {o('im.ppm')}", 0),
        ("pfsclamp", "8mp PFM", f"pfsinpfm {pfm} | pfsclamp --max 1 | pfsoutppm {o('pfs.ppm')}", 0),
        ("OpenCV/numpy", "8mp PFM",
         cv(f"{img}; cv2.imwrite('{out_cv}', (np.clip(img, 0, 1) * 255 + 0.5).astype(np.uint8))"), 0),
    ])
    job("gamma (v / max)^(1/2.2)", [
        ("hdrtone gamma", "8mp PFM", ht("gamma"), None),
        ("OpenCV Tonemap(2.2)", "8mp PFM",
         cv(f"{img}; r = cv2.createTonemap(2.2).process(img); "
            f"cv2.imwrite('{out_cv}', (np.clip(r, 0, 1) * 255 + 0.5).astype(np.uint8))"), 0),
    ])
    job("equalize (v - min) / (max - min)", [
        ("hdrtone equalize", "8mp PFM", ht("equalize"), None),
        ("OpenCV normalize", "8mp PFM",
         cv(f"{img}; r = cv2.normalize(img, None, 0, 255, cv2.NORM_MINMAX); "
            f"cv2.imwrite('{out_cv}', r.astype(np.uint8))"), 0),
    ])
    job("reinhard02 global", [
        ("hdrtone reinhard02", "8mp PFM", ht("reinhard02"), None),
        ("hdrtone reinhard02", "8mp RGBE", ht("reinhard02", src=hdr), None),
        ("pfstmo_reinhard02", "8mp PFM", pfs(pfm, "pfstmo_reinhard02"), 0),
        ("luminance-hdr-cli", "8mp RGBE", lhdr(hdr, "--tmo reinhard02"), 1),
    ])
    job("reinhard02 --local", [
        ("hdrtone reinhard02 --local", "8mp PFM", ht("reinhard02", "--local"), None),
        ("hdrtone reinhard02 --local", "8mp RGBE", ht("reinhard02", "--local", src=hdr), None),
        ("pfstmo_reinhard02 -s", "8mp PFM", pfs(pfm, "pfstmo_reinhard02 -s"), 0),
        ("luminance-hdr-cli", "8mp RGBE", lhdr(hdr, "--tmo reinhard02 --tmoR02Scales true"), 1),
    ])
    job("drago03", [
        ("hdrtone drago03", "8mp PFM", ht("drago03"), None),
        ("hdrtone drago03", "8mp RGBE", ht("drago03", src=hdr), None),
        ("pfstmo_drago03", "8mp PFM", pfs(pfm, "pfstmo_drago03"), 0),
        ("luminance-hdr-cli", "8mp RGBE", lhdr(hdr, "--tmo drago"), 1),
        ("OpenCV TonemapDrago", "8mp PFM",
         cv(f"{img}; r = cv2.createTonemapDrago().process(img); "
            f"cv2.imwrite('{out_cv}', (np.clip(r, 0, 1) * 255 + 0.5).astype(np.uint8))"), 0),
    ])
    job("reinhard05", [
        ("hdrtone reinhard05", "8mp PFM", ht("reinhard05"), None),
        ("hdrtone reinhard05", "8mp RGBE", ht("reinhard05", src=hdr), None),
        ("pfstmo_reinhard05", "8mp PFM", pfs(pfm, "pfstmo_reinhard05"), 0),
        ("luminance-hdr-cli", "8mp RGBE", lhdr(hdr, "--tmo reinhard05"), 1),
        ("OpenCV TonemapReinhard", "8mp PFM",
         cv(f"{img}; r = cv2.createTonemapReinhard().process(img); "
            f"cv2.imwrite('{out_cv}', (np.clip(r, 0, 1) * 255 + 0.5).astype(np.uint8))"), 0),
    ])
    job("mantiuk08", [
        ("hdrtone mantiuk08", "8mp PFM", ht("mantiuk08"), None),
        ("hdrtone mantiuk08", "8mp RGBE", ht("mantiuk08", src=hdr), None),
        ("pfstmo_mantiuk08", "8mp PFM", pfs(pfm, "pfstmo_mantiuk08", gamma=False), 0),
        ("luminance-hdr-cli", "8mp RGBE", lhdr(hdr, "--tmo mantiuk08"), 1),
    ])
    job("display curves (no reference tool)", [
        (f"hdrtone {op}", "8mp PFM", ht(op), None)
        for op in ("aces", "aces-hill", "hable", "agx", "pbr-neutral", "lottes", "reinhard-extended",
                   "equalize-clamp", "clamp-gamma")
    ])


def main():
    t0 = time.perf_counter()
    prepare()
    micro_text = micro()
    io_jobs()
    png_jobs()
    operator_jobs()
    elapsed = time.perf_counter() - t0
    load = os.getloadavg()
    stamp = datetime.datetime.now().strftime("%Y-%m-%d_%H%M")
    head = (f"# hdrtone benchmarks, {stamp}\n\n"
            f"Machine: {os.cpu_count()} CPUs; load average at the end {load[0]:.2f} {load[1]:.2f} "
            f"{load[2]:.2f}; {A.runs} alternating runs per tool, medians; suite took {elapsed:.0f} s.\n"
            "Input: mpi_atrium_3 (../shared/data/ppm) tiled with `hdrtone tile` (mirrored). "
            "Outputs: binary PPM (P6) for hdrtone, pfstools and OpenCV; luminance-hdr-cli writes JPEG "
            "(its CLI has no PPM writer that we know of) and reads RGBE (it has no PFM reader).\n")
    text = (head + "\n## Whole processes, file to file\n\n" + fmt_rows() + "\n\n" +
            "".join(n + "\n" for n in NOTES) + micro_text)
    os.makedirs(A.results, exist_ok=True)
    for name in (f"{stamp}.md", "latest.md"):
        with open(os.path.join(A.results, name), "w") as f:
            f.write(text)
    print(text)


main()
