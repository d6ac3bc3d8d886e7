#!/usr/bin/env python3
"""krajina lab's report: reads DIR/meta.json and DIR/<experiment>/{status.json,*.csv,images}, computes the image
metrics (scikit-image: PSNR and SSIM against the reference render of the same camera; popping), draws the plots
(matplotlib) and writes DIR/report.md and DIR/report.html. Usage: report.py DIR

`krajina lab` runs it after the experiments; it can be rerun alone on a lab folder.
"""
import csv
import html
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from skimage.io import imread  # noqa: E402
from skimage.metrics import peak_signal_noise_ratio, structural_similarity  # noqa: E402

ORDER = ["table2", "table3", "graph1", "graph2", "graph3", "methods", "scaling", "sky", "fig41"]
DPI = 80

# ---- The thesis's numbers (Czech thesis, chapter 4; machines: 1 Pentium 4-M 2.2 GHz + Mobility Radeon 7500,
# 2 Pentium D 915 + Radeon X300, 3 Pentium Dual-Core E5200 + Radeon HD3650; 1025² heightmap, 1024×768). ----
# Table 2: build and update ms per machine (vertices and memory are in table2.csv from core's thesisTable2).
THESIS_T2_BUILD = {"none": (234, 179, 157), "1": (11134, 9158, 8233), "2": (1439, 1160, 1051),
                   "3": (281, 229, 203), "1+2": (2373, 1923, 1736), "1+3": (1313, 1094, 980)}
THESIS_T2_UPDATE = {"none": (211, 153, 118), "1": (205, 148, 115), "2": (46, 33, 26), "3": (47, 34, 27),
                    "1+2": (48, 32, 25), "1+3": (54, 33, 25)}
# Graph 1: "only about 3000 triangles fit in 40 ms (25 fps) on machine 3". Graph 2's triangle axis (8/16/32
# segments): 1533 … 4212 triangles, up to ~80 ms (the bars' heights are not in the text).
THESIS_G1_POINT = (3000, 40.0)
THESIS_G2_TRIANGLES = [1533, 2046, 2254, 2538, 2901, 3270, 3420, 4212]
# Anchors (REFERENCES.md).
CDLOD_SELECT_MS = (0.075, 0.085)  # Strugar 2009, E8500, 16k²–48k² maps
ROAM_SIMPLISTIC_TRIS_PER_MS = 20000  # Turner 2000, split-only
MARTINI_ERROR_MAP_MS = 140  # Mapbox Martini, 1025², JavaScript


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fnum(v):
    try:
        x = float(v)
        return x if math.isfinite(x) else None
    except (TypeError, ValueError):
        return None


def fmt(v, digits=3):
    """A number for a table: `digits` significant digits, thousands apart; ∞ for +inf, – for none."""
    try:
        x = float(v)
    except (TypeError, ValueError):
        return "–"
    if math.isinf(x) and x > 0:
        return "∞"
    if not math.isfinite(x):
        return "–"
    if x == 0:
        return "0"
    if abs(x) >= 1000:
        return f"{x:,.0f}".replace(",", " ")
    if abs(x) >= 100:
        return f"{x:.0f}"
    mag = int(math.floor(math.log10(abs(x))))
    return f"{x:.{max(0, digits - 1 - mag)}f}"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def finish(fig, ax, d, name, title, out, xlabel=None, ylabel=None):
    """Labels, legend, the PNG in the experiment's folder and its line in the report."""
    if xlabel:
        ax.set_xlabel(xlabel)
    if ylabel:
        ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(fontsize=7)
    save(fig, os.path.join(d, f"{name}.png"))
    out.append(f"![{title}]({name}/{name}.png)")


def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    ch = 3 if kind == b"PF" else 1
    return data.reshape(h, w, ch)[::-1]  # rows are stored bottom to top


# ---------------------------------------------------------------------------------------------------------------
def sec_table2(d, out):
    rows = read_csv(os.path.join(d, "table2.csv"))
    body = []
    for r in rows:
        s = r["search"]
        b, u = THESIS_T2_BUILD[s], THESIS_T2_UPDATE[s]
        body.append([s, f"{r['vertices']} ({r['thesis_vertices']})",
                     f"{fmt(r['memory_kB_thesis_layout'], 4)} ({r['thesis_memory_kB']})", fmt(r["memory_kB_krajina"], 4),
                     f"{fmt(r['build_ms'])} ({b[0]} / {b[1]} / {b[2]})", f"{fmt(r['update_ms'])} ({u[0]} / {u[1]} / {u[2]})"])
    out.append("Thesis values in brackets (build and update: machines 1 / 2 / 3). Memory “as the thesis stored it” "
               "counts 32 B per vertex (position, normal, texture coordinate) and 12 B per triangle; krajina stores "
               "21 B per vertex and 4 B per index.")
    out.append(table(["search", "vertices", "memory kB, thesis layout", "memory kB, krajina", "build ms",
                      "update ms"], body))
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4))
    names = [r["search"] for r in rows]
    x = np.arange(len(names))
    for ax, key, thesis, title in ((axes[0], "build_ms", THESIS_T2_BUILD, "build"),
                                   (axes[1], "update_ms", THESIS_T2_UPDATE, "height update")):
        ax.bar(x - 0.3, [float(r[key]) for r in rows], 0.2, label="krajina", color="C0")
        for m in range(3):
            ax.bar(x - 0.1 + 0.2 * m, [thesis[n][m] for n in names], 0.2, label=f"thesis machine {m + 1}",
                   color=["#bbbbbb", "#888888", "#444444"][m])
        ax.set_yscale("log")
        ax.set_xticks(x, names)
        ax.set_xlabel("duplicate-vertex search")
        ax.set_ylabel("time [ms]")
        ax.set_title(f"Table 2: {title}")
    axes[0].legend(fontsize=7)
    save(fig, os.path.join(d, "table2.png"))
    out.append("![Table 2](table2/table2.png)")


def sec_table3(d, out):
    rows = read_csv(os.path.join(d, "table3.csv"))
    body = []
    for r in rows:
        t3 = fnum(r["thesis_e5200_ms"])
        med = fnum(r["median_ms"])
        speed = f"{fmt(t3 / med)}×" if t3 and med else "–"
        if r["note"]:
            body.append([r["map"], "–", r["note"], "–", "–",
                         " / ".join(x or "–" for x in (r["thesis_m1_ms"], r["thesis_m2_ms"], r["thesis_e5200_ms"])),
                         "–"])
            continue
        body.append([r["map"], fmt(float(r["bytes"]) / 1e6), fmt(r["median_ms"]), fmt(r["memcpy_ms"]),
                     fmt(r["ratio_to_memcpy"]),
                     " / ".join(x or "–" for x in (r["thesis_m1_ms"], r["thesis_m2_ms"], r["thesis_e5200_ms"])), speed])
    out.append("Medians, all cores, each bake alternating with a memcpy of the bytes it writes (the floor; into fresh "
               "memory for the splat and colour maps, which are built into fresh memory). "
               f"Anchor: Mapbox Martini's 1025² RTIN error map takes ~{MARTINI_ERROR_MAP_MS} ms in JavaScript.")
    out.append(table(["map", "MB out", "median ms", "memcpy ms", "× memcpy", "thesis ms (1 / 2 / 3)",
                      "machine 3 / krajina"], body))
    fig, ax = plt.subplots(figsize=(8, 3.6))
    shown = [r for r in rows if fnum(r["median_ms"]) is not None]
    y = np.arange(len(shown))
    ax.barh(y - 0.25, [float(r["median_ms"]) for r in shown], 0.25, label="krajina", color="C0")
    ax.barh(y, [float(r["memcpy_ms"]) if fnum(r["memcpy_ms"]) else 0 for r in shown], 0.25,
            label="memcpy of the same bytes", color="C2")
    ax.barh(y + 0.25, [fnum(r["thesis_e5200_ms"]) or 0 for r in shown], 0.25, label="thesis, machine 3 (E5200)",
            color="#666666")
    ax.set_yticks(y, [r["map"] for r in shown], fontsize=7)
    ax.set_xscale("log")
    finish(fig, ax, d, "table3", "Table 3: preprocessing", out, xlabel="time [ms]")


def sec_graph1(d, out):
    rows = read_csv(os.path.join(d, "graph1.csv"))
    out.append(table(["τ px", "triangles (median)", "adaptation ms (median)", "max ms"],
                     [[r["error_px"], fmt(r["triangles_median"]), fmt(r["select_median_ms"]), fmt(r["select_max_ms"])]
                      for r in rows]))
    fig, ax = plt.subplots(figsize=(6, 3.6))
    tris = np.array([float(r["triangles_median"]) for r in rows])
    ax.plot(tris, [float(r["select_median_ms"]) for r in rows], "o-", label="krajina roam")
    ax.plot(*THESIS_G1_POINT, "s", color="#444444", label="thesis, machine 3: ~3000 triangles in 40 ms")
    t = np.linspace(0, max(tris.max(), 4000), 50)
    ax.plot(t, t / ROAM_SIMPLISTIC_TRIS_PER_MS, "--", color="C1", label="ROAM Simplistic ~20 000 triangles/ms")
    ax.axhline(40, color="gray", lw=0.8, ls=":", label="40 ms = 25 fps")
    finish(fig, ax, d, "graph1", "Graph 1: ROAM", out, xlabel="triangles", ylabel="adaptation time [ms]")


def sec_graph2(d, out):
    rows = read_csv(os.path.join(d, "graph2.csv"))
    out.append(table(["segments", "τ px", "triangles (median)", "adaptation ms (median)", "max ms"],
                     [[r["segments"], r["error_px"], fmt(r["triangles_median"]), fmt(r["select_median_ms"]),
                       fmt(r["select_max_ms"])] for r in rows]))
    out.append("The thesis's Graph 2 (machine 3) spans " + ", ".join(str(t) for t in THESIS_G2_TRIANGLES)
               + " triangles on its axis, up to ~80 ms, for 8, 16 and 32 segments; the bars' heights are in the "
               "image only. Its text: the segment count barely changes the speed but raises the far detail.")
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for seg in dict.fromkeys(r["segments"] for r in rows):
        rs = [r for r in rows if r["segments"] == seg]
        ax.plot([float(r["triangles_median"]) for r in rs], [float(r["select_median_ms"]) for r in rs], "o-",
                label=f"krajina roam, {seg} segments")
    for t in THESIS_G2_TRIANGLES:
        ax.axvline(t, color="#999999", lw=0.6, ls=":")
    ax.axhline(40, color="gray", lw=0.8, ls="--", label="40 ms = 25 fps; dotted: the thesis's triangle counts")
    finish(fig, ax, d, "graph2", "Graph 2: ROAM segments", out, xlabel="triangles", ylabel="adaptation time [ms]")


def sec_graph3(d, out, meta):
    rows = read_csv(os.path.join(d, "frames.csv"))
    ms = np.array([float(r["frame_ms"]) for r in rows])
    fps = 1000.0 / ms
    st = json.load(open(os.path.join(d, "status.json"))).get("settings", {})
    out.append(table(["frames", "size", "triangles (median)", "FPS mean", "FPS min", "frame ms median",
                      "frame ms p99", "LOD select ms median"],
                     [[len(rows), st.get("size", "?"), fmt(np.median([float(r["triangles"]) for r in rows])),
                       fmt(1000.0 / ms.mean()), fmt(fps.min()), fmt(np.median(ms)), fmt(np.percentile(ms, 99)),
                       fmt(np.median([float(r["select_ms"]) for r in rows]))]]))
    out.append("FPS mean is frames over total time (1000 / mean frame ms), FPS min the slowest frame's. The thesis's "
               "Graph 3 (FPS average and minimum on its three machines, a ~40 000-triangle model) survives only as "
               "an image its text does not carry; its text says the method is faster than its ROAM, that the "
               "minimum FPS is low but only in one-off drops, and that the average makes it usable on weaker "
               f"machines. Here the frame is rendered by {meta.get('gl_renderer', '?')}: on a software rasteriser "
               "the frame time is the rasterisation, not the LOD.")
    fig, ax = plt.subplots(figsize=(7, 3.2))
    ax.plot(fps, lw=0.8, label="FPS per frame")
    ax.axhline(1000.0 / ms.mean(), color="C1", label=f"mean {1000.0 / ms.mean():.1f}")
    ax.axhline(fps.min(), color="C3", ls="--", label=f"min {fps.min():.1f}")
    ax.axhline(25, color="gray", ls=":", label="25 fps (the thesis's real-time line)")
    finish(fig, ax, d, "graph3", "Graph 3: nested rings, thesis layout", out,
           xlabel="frame of the automatic camera", ylabel="frames per second [1/s]")


def method_metrics(d):
    """quality.csv (PSNR, SSIM per frame against the reference) and popping.csv (the largest per-pixel change a
    small camera step makes, against the reference's own)."""
    rows = read_csv(os.path.join(d, "frames.csv"))
    img = {}
    for r in rows:
        img[(r["method"], r["error_px"], int(r["frame"]), int(r["sub_step"]))] = r["image"]
    ref_tau = next(r["error_px"] for r in rows if r["method"] == "reference")
    cache = {}

    def load(key):
        if key not in cache:
            cache[key] = imread(os.path.join(d, img[key]))[..., :3].astype(np.float64)
        return cache[key]

    def change(m, t, f):
        a, b = load((m, t, f, 0)), load((m, t, f, 1))
        return np.abs(a - b).max(axis=2)  # per pixel, the largest channel change (0–255)

    quality, popping = [], []
    for (m, t, f, sub), _ in sorted(img.items()):
        if sub != 0 or m == "reference":
            continue
        ref = load(("reference", ref_tau, f, 0))
        a = load((m, t, f, 0))
        identical = np.array_equal(ref, a)  # PSNR is infinite (skimage would divide by zero)
        quality.append({"method": m, "error_px": t, "frame": f,
                        "psnr_db": math.inf if identical else peak_signal_noise_ratio(ref, a, data_range=255),
                        "ssim": structural_similarity(ref, a, channel_axis=2, data_range=255)})
    for (m, t, f, sub), _ in sorted(img.items()):
        if sub != 1:
            continue
        dm, dr = change(m, t, f), change("reference", ref_tau, f)
        # What the method's own mesh changes add to the motion: per pixel, beyond the reference's change.
        excess = np.maximum(dm - dr, 0)
        popping.append({"method": m, "error_px": t, "frame": f, "max_change": dm.max(),
                        "p999_change": np.percentile(dm, 99.9), "reference_max_change": dr.max(),
                        "reference_p999_change": np.percentile(dr, 99.9), "excess_max": excess.max(),
                        "excess_p999": np.percentile(excess, 99.9)})
    for name, data in (("quality.csv", quality), ("popping.csv", popping)):
        if data:
            with open(os.path.join(d, name), "w", newline="") as fh:
                w = csv.DictWriter(fh, fieldnames=list(data[0].keys()))
                w.writeheader()
                w.writerows(data)
    return quality, popping


def sec_methods(d, out, meta):
    summary = read_csv(os.path.join(d, "summary.csv"))
    quality, popping = method_metrics(d)
    st = json.load(open(os.path.join(d, "status.json"))).get("settings", {})

    def of(data, m, t, key, agg):
        v = [x[key] for x in data if x["method"] == m and x["error_px"] == t]
        return agg(v) if v else None

    body = []
    for r in summary:
        m, t = r["method"], r["error_px"]
        body.append([m, "–" if m == "reference" else fmt(t), fmt(r["build_ms"]), fmt(float(r["mesh_bytes"]) / 1e6),
                     fmt(float(r["gpu_bytes"]) / 1e6), fmt(r["select_median_ms"]), fmt(r["frame_median_ms"]),
                     fmt(r["gpu_terrain_median_ms"]), fmt(r["triangles_median"]), fmt(r["measured_error_max_px"]),
                     "reference" if m == "reference" else
                     f"{fmt(of(quality, m, t, 'psnr_db', np.median))} / {fmt(of(quality, m, t, 'psnr_db', np.min))}",
                     "1" if m == "reference" else
                     f"{fmt(of(quality, m, t, 'ssim', np.median), 4)} / {fmt(of(quality, m, t, 'ssim', np.min), 4)}",
                     f"{fmt(of(popping, m, t, 'p999_change', np.max))} / "
                     f"{fmt(of(popping, m, t, 'reference_p999_change', np.max))}",
                     "–" if m == "reference" else f"{fmt(of(popping, m, t, 'excess_max', np.max))} / "
                     f"{fmt(of(popping, m, t, 'excess_p999', np.max))}"])
    out.append(f"{st.get('frames', '?')} frames of the automatic camera at {st.get('size', '?')}, "
               f"rendered by {meta.get('gl_renderer', '?')}; the methods are the registry's "
               f"({', '.join(st.get('methods', []))}). Frame ms: select to glFinish (CPU wall); GPU ms: the "
               "terrain pass's timer query; select ms: the LOD update. Measured error: the largest vertical "
               "screen-space error of the drawn mesh against the heightmap (every "
               f"{st.get('error_every', '?')}th frame). PSNR / SSIM (scikit-image, median / worst frame; ∞: identical "
               "images) against the reference method's render of the same camera. Step change: the 99.9th "
               "percentile of the per-pixel change (0–255, the largest channel's) when the camera moves "
               f"{st.get('pop_step', 'a small step')}, every {st.get('pop_every', '?')}th frame, beside the "
               "reference's own (what the motion alone does); popping: the largest and the 99.9th-percentile "
               "per-pixel change beyond the reference's (what the method's mesh changes add), worst pair. "
               f"Rings: {st.get('rings', '')}; their τ is fixed at build, and their τ column is the bound that layout "
               "achieves for this view (errorBoundPx). Anchor: CDLOD selection "
               f"{CDLOD_SELECT_MS[0]}–{CDLOD_SELECT_MS[1]} ms per frame on 16k²–48k² maps (Strugar, E8500).")
    failed_path = os.path.join(d, "failed.csv")
    if os.path.exists(failed_path):
        out.append("Not measured (the build refused this map): " + "; ".join(
            f"{r['method']}: {r['error']}" for r in read_csv(failed_path)) + ".")
    out.append(table(["method", "τ px", "build ms", "mesh MB", "GPU MB", "select ms", "frame ms", "GPU terrain ms",
                      "triangles", "error px max", "PSNR dB", "SSIM", "step change p99.9 / reference's",
                      "popping max / p99.9"], body))
    labels = [f"{r['method']}\nτ={r['error_px']}" if r["method"] != "reference" else "reference" for r in summary]
    x = np.arange(len(summary))
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    axes[0].bar(x - 0.2, [float(r["frame_median_ms"]) for r in summary], 0.4, label="frame (CPU wall)")
    axes[0].bar(x + 0.2, [float(r["gpu_terrain_median_ms"]) for r in summary], 0.4, label="GPU terrain pass")
    axes[0].set_ylabel("time per frame [ms], median")
    axes[0].set_title("Frame cost")
    axes[0].legend(fontsize=7)
    axes[1].bar(x, [float(r["select_median_ms"]) for r in summary], 0.5, color="C2", label="krajina LOD update")
    axes[1].axhspan(*CDLOD_SELECT_MS, color="C1", alpha=0.4, label="Strugar's CDLOD selection (E8500)")
    axes[1].set_yscale("log")
    axes[1].set_ylabel("LOD update [ms], median")
    axes[1].set_title("LOD CPU time")
    axes[1].legend(fontsize=7)
    for ax in axes:
        ax.set_xticks(x, labels, fontsize=6)
    save(fig, os.path.join(d, "methods_cost.png"))
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4))
    for m in sorted({r["method"] for r in summary} - {"reference"}):
        rs = [r for r in summary if r["method"] == m]
        tri = [float(r["triangles_median"]) for r in rs]
        axes[0].plot(tri, [of(quality, m, r["error_px"], "psnr_db", np.median) for r in rs], "o-", label=m)
        axes[1].plot(tri, [of(quality, m, r["error_px"], "ssim", np.median) for r in rs], "o-", label=m)
        axes[2].plot([float(r["error_px"]) for r in rs],
                     [of(popping, m, r["error_px"], "excess_p999", np.max) for r in rs], "o-", label=m)
    axes[0].set_xlabel("triangles (median)")
    axes[0].set_ylabel("PSNR vs reference [dB], median\n(∞, identical images, not drawn)")
    axes[1].set_xlabel("triangles (median)")
    axes[1].set_ylabel("SSIM vs reference, median")
    axes[2].set_xlabel("τ [px]")
    axes[2].set_ylabel("popping: p99.9 [0–255]")
    axes[2].set_title("change beyond the reference's", fontsize=9)
    for ax in axes:
        ax.legend(fontsize=7)
    for ax in axes[:2]:
        ax.ticklabel_format(style="sci", scilimits=(0, 0), axis="x")
    save(fig, os.path.join(d, "methods_quality.png"))
    out.append("![Frame cost and LOD time](methods/methods_cost.png)")
    out.append("![Image quality and popping](methods/methods_quality.png)")


def sec_scaling(d, out):
    rows = read_csv(os.path.join(d, "scaling.csv"))
    methods = list(dict.fromkeys(r["method"] for r in rows))
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4))
    body = []
    skipped = [f"{r['method']} at {r['size']}² ({r['skipped']})" for r in rows if r["skipped"]]
    for m in methods:
        rs = [r for r in rows if r["method"] == m and not r["skipped"]]
        n = np.array([float(r["samples"]) for r in rs])
        cells = [m]
        for ax, key, label in ((axes[0], "build_ms", "build [ms]"), (axes[1], "mesh_bytes", "memory [bytes]"),
                               (axes[2], "select_median_ms", "LOD update per frame [ms]")):
            v = np.array([float(r[key]) for r in rs])
            ok = (v > 0) & (n > 0)
            slope = np.polyfit(np.log(n[ok]), np.log(v[ok]), 1)[0] if ok.sum() >= 2 else float("nan")
            ax.loglog(n, v, "o-", label=f"{m} (∝ n^{slope:.2f})")
            ax.set_xlabel("heightmap samples n")
            ax.set_ylabel(label)
            cells.append(fmt(slope))
        body.append(cells + [" / ".join(fmt(r["build_ms"]) for r in rs)])
    for ax in axes:
        ax.legend(fontsize=6)
    save(fig, os.path.join(d, "scaling.png"))
    sizes = list(dict.fromkeys(r["size"] for r in rows))
    out.append(f"Sizes {', '.join(s + '²' for s in sizes)} (the lab's terrain resampled); exponents are the "
               "least-squares slopes on the log-log plot (1 = linear in the samples)."
               + (f" Skipped: {'; '.join(skipped)}." if skipped else ""))
    out.append(table(["method", "build exponent", "memory exponent", "update exponent", "build ms per size"], body))
    out.append("![Scaling](scaling/scaling.png)")


def sec_sky(d, out):
    rows = read_csv(os.path.join(d, "sky.csv"))
    ref = read_pfm(os.path.join(d, "reference-cpu.pfm")).astype(np.float64)
    body, diffs = [], []
    for r in rows:
        rel, ssim = None, None
        if r["image"]:
            g = read_pfm(os.path.join(d, r["image"])).astype(np.float64)
            # Units differ (display units vs radiance per unit solar irradiance; the thesis models are colours):
            # the best scale first, then what is left.
            s = (g * ref).sum() / max((g * g).sum(), 1e-30)
            rel = np.sqrt(((s * g - ref) ** 2).sum() / (ref ** 2).sum())
            lum = lambda im: np.log1p(im.mean(axis=2) / ref.mean())  # noqa: E731
            ssim = structural_similarity(lum(ref), lum(s * g), data_range=float(lum(ref).max() - lum(ref).min()))
        diffs.append(rel)
        body.append([r["model"], r["tier"], fmt(r["frame_ms_still"]), fmt(r["cost_ms_still"]), fmt(r["cost_ms_moving"]),
                     fmt(rel) if rel is not None else "–", fmt(ssim, 4) if ssim is not None else "–"])
    out.append("Cost: frames with no terrain, each row with its own renderer, rows taking turns frame by frame; the "
               "cost is the median per-frame difference to the row that draws no sky, with the sun still and with "
               "it moving 0.05° a frame (the physical sky rebuilds its sky-view LUT). Difference: the linear frame "
               "(before exposure) against the physical model's CPU reference (core/atmosphere.h, 64 segments per "
               "ray) in the same directions, after the least-squares scale (the models' units differ): relative "
               "RMS error, and SSIM of log luminance.")
    out.append(table(["model", "tier", "frame ms (still)", "sky cost ms, still", "sky cost ms, moving",
                      "rel. RMS vs CPU physical", "SSIM"], body))
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.4))
    labels = [f"{r['model']}\n{r['tier']}" for r in rows]
    x = np.arange(len(rows))
    axes[0].bar(x - 0.2, [float(r["cost_ms_still"]) for r in rows], 0.4, label="sun still")
    axes[0].bar(x + 0.2, [float(r["cost_ms_moving"]) for r in rows], 0.4, label="sun moving")
    axes[0].set_ylabel("sky cost per frame [ms]")
    axes[0].legend(fontsize=7)
    axes[1].bar(x, [v if v is not None else 0 for v in diffs], 0.5, color="C3")
    axes[1].set_ylabel("relative RMS vs physical CPU reference")
    for ax in axes:
        ax.set_xticks(x, labels, fontsize=6)
    save(fig, os.path.join(d, "sky.png"))
    out.append("![Sky cost and difference](sky/sky.png)")


def sec_fig41(d, out):
    rows = read_csv(os.path.join(d, "fig41.csv"))
    titles = {"thesis1": "1: height only", "thesis2": "2: sun on the haze", "thesis3": "3: sun over the dome"}
    fig, axes = plt.subplots(1, len(rows), figsize=(4 * len(rows), 2.6))
    for ax, r in zip(np.atleast_1d(axes), rows):
        ax.imshow(imread(os.path.join(d, r["image"])))
        ax.set_title(titles.get(r["model"], r["model"]), fontsize=9)
        ax.axis("off")
    save(fig, os.path.join(d, "fig41.png"))
    out.append("The thesis's Figure 4.1 (left to right: colouring by the vertex's height only; plus the haze's "
               "colour by the angle to the light; plus that angle over the whole dome — its final choice) as "
               "krajina draws them, one view, sun at azimuth 290°, elevation 25°. The thesis's own figure is a "
               "photograph of its screen that its text does not carry.")
    out.append(table(["model", "mean R", "mean G", "mean B"],
                     [[r["model"], fmt(r["mean_r"]), fmt(r["mean_g"]), fmt(r["mean_b"])] for r in rows]))
    out.append("![Figure 4.1](fig41/fig41.png)")


SECTIONS = {"table2": sec_table2, "table3": sec_table3, "graph1": sec_graph1, "graph2": sec_graph2,
            "graph3": sec_graph3,
            "methods": sec_methods, "scaling": sec_scaling, "sky": sec_sky, "fig41": sec_fig41}


# ---------------------------------------------------------------------------------------------------------------
def inline_html(text):
    t = html.escape(text, quote=False)
    t = re.sub(r"`([^`]+)`", r"<code>\1</code>", t)
    t = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", t)
    t = re.sub(r"\[([^\]]+)\]\(([^)]+)\)", r'<a href="\2">\1</a>', t)
    return t


def to_html(md):
    out = ["<!doctype html><html><head><meta charset='utf-8'><title>krajina lab</title><style>"
           "body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}"
           "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:2px 6px}"
           "img{max-width:100%}code{background:#eee}</style></head><body>"]
    for block in md.split("\n\n"):
        lines = block.strip().split("\n")
        if not lines[0]:
            continue
        if lines[0].startswith("#"):
            level = len(lines[0]) - len(lines[0].lstrip("#"))
            out.append(f"<h{level} id='{lines[0].lstrip('# ').split(':')[0].lower()}'>"
                       f"{inline_html(lines[0].lstrip('# '))}</h{level}>")
            lines = lines[1:]
            if not lines:
                continue
        m = re.fullmatch(r"!\[([^\]]*)\]\(([^)]+)\)", lines[0])
        if m:
            out.append(f"<p><img alt='{html.escape(m.group(1))}' src='{html.escape(m.group(2))}'></p>")
        elif lines[0].startswith("|"):
            cells = [[c.strip() for c in ln.strip().strip("|").split("|")] for ln in lines if not ln.startswith("|---")]
            out.append("<table><tr>" + "".join(f"<th>{inline_html(c)}</th>" for c in cells[0]) + "</tr>")
            out += ["<tr>" + "".join(f"<td>{inline_html(c)}</td>" for c in r) + "</tr>" for r in cells[1:]]
            out.append("</table>")
        elif lines[0].startswith("- "):
            out.append("<ul>" + "".join(f"<li>{inline_html(ln[2:])}</li>" for ln in lines) + "</ul>")
        else:
            out.append(f"<p>{inline_html(' '.join(lines))}</p>")
    out.append("</body></html>")
    return "\n".join(out)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: report.py DIR")
    root = sys.argv[1]
    meta = json.load(open(os.path.join(root, "meta.json")))
    md = ["# krajina lab: the thesis's chapter 4, reproduced",
          "- **machine**: {cpu}, {cores} cores; GL renderer {gl_renderer} ({gl_version})".format(**meta) + "\n"
          + f"- **commit**: {meta['commit'] or 'unknown'}{' (with uncommitted changes)' if meta.get('dirty') else ''}, "
            f"krajina {meta['version']}; report of {meta['date']}\n"
          + f"- **terrain**: {meta['heightmap']}, {meta['terrain']['width']}×{meta['terrain']['height']} samples, "
            f"{meta['terrain']['spacing_m']} m spacing\n"
          + f"- **settings**: {'--quick' if meta['quick'] else 'defaults'}; LOD methods in the registry: "
            f"{', '.join(meta['methods'])}; load average at the end {meta.get('load_average', '?')}"
          + (f"\n- **note**: {meta['note']}" if meta.get("note") else ""),
          "Each section: what krajina measured on this machine beside the thesis's numbers (its Tables 2–3, Graphs "
          "1–3 and Figure 4.1; 1025² heightmap, 1024×768, on a Pentium Dual-Core E5200 + Radeon HD3650 and two "
          "older machines) and the anchors of REFERENCES.md. Every table's source CSV is in the experiment's folder."]
    failures = 0
    for name in ORDER:
        d = os.path.join(root, name)
        sp = os.path.join(d, "status.json")
        if not os.path.exists(sp):
            continue
        status = json.load(open(sp))
        md.append(f"## {name}: {status['title']}")
        s = status["status"]
        if s == "not available":
            md.append(f"**not available**: {status['error']}.")
            continue
        if s != "ok":
            failures += 1
            md.append(f"**failed**: {status.get('error', '?')}")
            continue
        settings = status.get("settings", {})
        md.append(f"Ran {status['seconds']:.1f} s on {status['date']} (commit {status.get('commit') or '?'}); "
                  f"settings: `{json.dumps(settings)}`.")
        body = []
        try:
            fn = SECTIONS[name]
            fn(d, body, meta) if fn.__code__.co_argcount == 3 else fn(d, body)
        except Exception as e:  # a broken section is reported, the others still appear
            failures += 1
            body = [f"**failed in the report**: {type(e).__name__}: {e}"]
        md += body
    text = "\n\n".join(md) + "\n"
    with open(os.path.join(root, "report.md"), "w") as f:
        f.write(text)
    with open(os.path.join(root, "report.html"), "w") as f:
        f.write(to_html(text))
    print(f"report.py: {os.path.join(root, 'report.md')}, report.html ({failures} section(s) failed)")


if __name__ == "__main__":
    main()
