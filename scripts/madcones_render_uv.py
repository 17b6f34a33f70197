#!/usr/bin/python3
"""madcones-render-uv: pictures of a flattening, from its textured OBJ (v, vt, f v/vt, l).

  madcones-render-uv LAYOUT.uv.obj [--uv-png FILE] [--checker-png FILE] [--up auto|x|y|z]

--uv-png: the UV layout, faces coloured by log area distortion log(A_uv / A) (both areas
normalised to total 1, so the colours do not depend on the OBJ's units), flipped faces
outlined in black, the seams (the OBJ's `l` lines) drawn on both of their sides.
--checker-png: the mesh from front and back with a checkerboard laid through the UVs, the
look of the flattening figures of Soliman, Slepčev and Crane (2018): a conformal map keeps
the squares square; their size shows the area distortion.
Any OBJ with per-corner texture coordinates works (madcones and madcones-flatten write them).
Needs Debian's python3-numpy and python3-matplotlib.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402

AXES = {"x": np.array([1.0, 0.0, 0.0]), "y": np.array([0.0, 1.0, 0.0]), "z": np.array([0.0, 0.0, 1.0])}


def version_text(prog):
    """What --version prints; the build fills in the version and git commit."""
    return "%s @PROJECT_VERSION@ (git @MADCONES_GIT_HASH@)\nPython %s, numpy %s, matplotlib %s" % (
        prog, sys.version.split()[0], np.__version__, matplotlib.__version__)


def read_obj(path):
    """Positions, UVs, per-corner vertex and UV indices (0-based), seam vertex pairs."""
    v, vt, fv, ft, lines = [], [], [], [], []
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            if w[0] == "v":
                v.append([float(x) for x in w[1:4]])
            elif w[0] == "vt":
                vt.append([float(x) for x in w[1:3]])
            elif w[0] == "f":
                if len(w) != 4:
                    raise ValueError("%s: only triangles are drawn, found a face of %d corners" % (path, len(w) - 1))
                corners = [c.split("/") for c in w[1:]]
                if any(len(c) < 2 or not c[1] for c in corners):
                    raise ValueError("%s: a face without texture coordinates (f v/vt expected)" % path)
                fv.append([int(c[0]) - 1 for c in corners])
                ft.append([int(c[1]) - 1 for c in corners])
            elif w[0] == "l":
                ids = [int(x.split("/")[0]) - 1 for x in w[1:]]
                lines.extend(zip(ids[:-1], ids[1:]))
    if not fv:
        raise ValueError("%s: no faces" % path)
    return np.array(v), np.array(vt), np.array(fv), np.array(ft), lines


def signed_areas(p2):
    a, b, c = p2[:, 0], p2[:, 1], p2[:, 2]
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def log_area(pos, uv, fv, ft):
    """Per face log(A_uv / A), both normalised to total 1; flipped faces; face weights A."""
    p = pos[fv]
    area3 = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    area2 = signed_areas(uv[ft])
    with np.errstate(divide="ignore"):
        la = np.log(np.abs(area2) / np.abs(area2).sum()) - np.log(area3 / area3.sum())
    return la, area2 <= 0, area3 / area3.sum()


def weighted_quantile(values, weights, q):
    order = np.argsort(values)
    cum = np.cumsum(weights[order])
    return values[order][min(np.searchsorted(cum, q * cum[-1]), len(values) - 1)]


def render_uv(path, pos, uv, fv, ft, seams, title, dpi=110):
    la, flipped, weight = log_area(pos, uv, fv, ft)
    finite = np.isfinite(la)
    # Colour limits at the 98th percentile of |log area| weighted by UV area — what the picture
    # shows — so that faces the layout shrinks to nothing (thin features, cones) do not wash
    # out the rest.
    uv_weight = np.abs(signed_areas(uv[ft]))
    vmax = max(weighted_quantile(np.abs(la[finite]), uv_weight[finite], 0.98) if finite.any() else 1.0, 1e-3)
    w, h = np.ptp(uv[:, 0]), np.ptp(uv[:, 1])
    aspect = min(max(h / max(w, 1e-300), 0.3), 2.5)
    fig, ax = plt.subplots(figsize=(7.5, 0.9 + 6.0 * aspect), dpi=dpi)
    colour = plt.get_cmap("RdBu_r")(0.5 + 0.5 * np.clip(np.nan_to_num(la, nan=0.0, posinf=vmax, neginf=-vmax) / vmax, -1, 1))
    ax.add_collection(PolyCollection(uv[ft], facecolors=colour, edgecolors="none", antialiased=False))
    # The chart outlines (UV edges of one face only) in grey; the seams, which are part of
    # them, in black on both of their sides: face edges whose vertex pair is a seam.
    uv_edges = {}
    for k in range(3):
        for a, b in zip(ft[:, k], ft[:, (k + 1) % 3]):
            key = (min(a, b), max(a, b))
            uv_edges[key] = uv_edges.get(key, 0) + 1
    outline = [(uv[a], uv[b]) for (a, b), n in uv_edges.items() if n == 1]
    if outline:
        ax.add_collection(LineCollection(outline, colors="0.45", linewidths=0.5))
    seam_set = {(min(a, b), max(a, b)) for a, b in seams}
    segments = []
    for k in range(3):
        a, b = fv[:, k], fv[:, (k + 1) % 3]
        on = np.array([(min(x, y), max(x, y)) in seam_set for x, y in zip(a, b)], dtype=bool)
        if on.any():
            segments.extend(np.stack([uv[ft[on, k]], uv[ft[on, (k + 1) % 3]]], axis=1))
    if segments:
        ax.add_collection(LineCollection(segments, colors="black", linewidths=0.7))
    if flipped.any():
        ax.add_collection(PolyCollection(uv[ft[flipped]], facecolors="none", edgecolors="black", linewidths=1.2))
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.02)
    ax.set_axis_off()
    sm = plt.cm.ScalarMappable(cmap="RdBu_r", norm=plt.Normalize(-vmax, vmax))
    fig.colorbar(sm, ax=ax, shrink=0.7, label="log area distortion log(σ₁σ₂)")
    rms = np.sqrt(np.sum(weight[finite] * la[finite] ** 2) / np.sum(weight[finite]))
    ax.set_title("%s\n%d faces, %d UV vertices, %d seam edges, %d flipped%s; log area RMS %.3g (by area), colours clipped at ±%.3g" % (
        title, len(fv), len(uv), len(seam_set), int(flipped.sum()), " (outlined)" if flipped.any() else "",
        rms, vmax), fontsize=9)
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)


def subdivide(fv, ft, pos, uv, levels):
    """Each triangle into 4^levels (positions and UVs interpolated linearly), so that the
    checkerboard is finer than the faces of a coarse mesh."""
    p, t = pos[fv], uv[ft]  # (F, 3, 3), (F, 3, 2)
    for _ in range(levels):
        m01, m12, m20 = (p[:, 0] + p[:, 1]) / 2, (p[:, 1] + p[:, 2]) / 2, (p[:, 2] + p[:, 0]) / 2
        n01, n12, n20 = (t[:, 0] + t[:, 1]) / 2, (t[:, 1] + t[:, 2]) / 2, (t[:, 2] + t[:, 0]) / 2
        p = np.concatenate([np.stack(s, axis=1) for s in ((p[:, 0], m01, m20), (m01, p[:, 1], m12), (m20, m12, p[:, 2]),
                                                          (m01, m12, m20))])
        t = np.concatenate([np.stack(s, axis=1) for s in ((t[:, 0], n01, n20), (n01, t[:, 1], n12), (n20, n12, t[:, 2]),
                                                          (n01, n12, n20))])
    return p, t


def render_checker(path, pos, uv, fv, ft, title, up_axis, squares=24, dpi=110):
    centre = pos.mean(axis=0)
    levels = 2 if len(fv) <= 20000 else 1 if len(fv) <= 120000 else 0
    p, t = subdivide(fv, ft, pos - centre, uv, levels)
    # Square size: the UV layout's area split into about squares² squares.
    area = np.abs(signed_areas(uv[ft])).sum()
    side = np.sqrt(area) / squares
    # The fraction of dark squares at four points of each (sub)triangle: square edges that
    # cross a triangle blend instead of stepping.
    dark = np.zeros(len(t))
    for b in ((2 / 3, 1 / 6, 1 / 6), (1 / 6, 2 / 3, 1 / 6), (1 / 6, 1 / 6, 2 / 3), (1 / 3, 1 / 3, 1 / 3)):
        c = (b[0] * t[:, 0] + b[1] * t[:, 1] + b[2] * t[:, 2]) / side
        dark += ((np.floor(c[:, 0]).astype(np.int64) + np.floor(c[:, 1]).astype(np.int64)) % 2) / 4.0
    light_colour, dark_colour = np.array([0.95, 0.95, 0.93]), np.array([0.20, 0.42, 0.70])
    base = (1 - dark)[:, None] * light_colour + dark[:, None] * dark_colour
    up = AXES[up_axis]
    depth = AXES[{"x": "z", "y": "z", "z": "y"}[up_axis]] * (-1.0 if up_axis == "z" else 1.0)
    right = np.cross(up, depth)
    normals = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True) + 1e-300
    w, h = np.ptp(pos @ right), np.ptp(pos @ up)
    aspect = min(max(h / max(w, 1e-300), 0.25), 2.0)
    fig, axes = plt.subplots(1, 2, figsize=(9, 0.8 + 3.4 * aspect), dpi=dpi)
    for ax, flip, name in zip(axes, (False, True), ("front", "back")):
        r, d = (-right, -depth) if flip else (right, depth)
        x, y, z = p @ r, p @ up, p @ d
        order = np.argsort(z.mean(axis=1))  # painter's algorithm: far first
        shade = 0.35 + 0.65 * np.abs(normals @ d)
        colour = np.clip(base * shade[:, None], 0, 1)
        ax.add_collection(PolyCollection(np.stack([x, y], axis=-1)[order], facecolors=colour[order], edgecolors="none",
                                         antialiased=False))
        ax.set_aspect("equal")
        ax.autoscale_view()
        ax.margins(0.04)
        ax.set_axis_off()
        ax.set_title(name, fontsize=9)
    fig.suptitle("%s: checkerboard through the UVs (%d squares across the layout)" % (title, squares), fontsize=10)
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="madcones-render-uv", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("obj", help="textured OBJ of a flattening (PREFIX.uv.obj)")
    ap.add_argument("--uv-png", help="write the UV layout picture here")
    ap.add_argument("--checker-png", help="write the checkerboard picture here")
    ap.add_argument("--up", default="auto", choices=["auto", "x", "y", "z"],
                    help="the mesh's up axis for the checkerboard views (auto: y, the OBJ convention)")
    ap.add_argument("--title", help="title of the pictures (default: the OBJ's file name)")
    ap.add_argument("--version", action="version", version=version_text("madcones-render-uv"))
    a = ap.parse_args(argv)
    if not a.uv_png and not a.checker_png:
        ap.error("nothing to do: give --uv-png and/or --checker-png")
    try:
        pos, uv, fv, ft, seams = read_obj(a.obj)
        if fv.max() >= len(pos) or ft.max() >= len(uv) or fv.min() < 0 or ft.min() < 0:
            raise ValueError("%s: a face refers to a vertex or texture coordinate that is not there" % a.obj)
    except (OSError, ValueError) as e:
        print("madcones-render-uv: error: %s" % e, file=sys.stderr)
        return 1
    title = a.title or os.path.basename(a.obj)
    if a.uv_png:
        render_uv(a.uv_png, pos, uv, fv, ft, seams, title)
    if a.checker_png:
        render_checker(a.checker_png, pos, uv, fv, ft, title, "y" if a.up == "auto" else a.up)
    return 0


if __name__ == "__main__":
    sys.exit(main())
