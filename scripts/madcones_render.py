#!/usr/bin/python3
"""madcones-render: pictures of a madcones results file (HDF5, layout version 2).

  madcones-render RESULTS.h5 [--output PREFIX] [--field final_log_scale_factor]

writes PREFIX.mesh.png (the mesh coloured by the log scale factor, cones as dots: red for
positive angle defects, blue for negative, area proportional to |angle|; front and back
views) and PREFIX.convergence.png (residual and active-set sizes against Newton iteration,
one band per Moreau–Yosida step); for a cone-budget run (--max-rms-u, --cones) also
PREFIX.budget.png (final cones against RMS u of every candidate and greedy step).
PREFIX defaults to the results file without ".h5".
Needs Debian's python3-h5py and python3-matplotlib.
"""
import argparse
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

AXES = {"x": np.array([1.0, 0.0, 0.0]), "y": np.array([0.0, 1.0, 0.0]), "z": np.array([0.0, 0.0, 1.0])}


def version_text(prog):
    """What --version prints; the build fills in the version and git commit."""
    return "%s @PROJECT_VERSION@ (git @MADCONES_GIT_HASH@)\nPython %s, numpy %s, h5py %s, matplotlib %s" % (
        prog, sys.version.split()[0], np.__version__, h5py.__version__, matplotlib.__version__)


def view_frame(positions, up_axis):
    """Camera frame with the file's up axis pointing up (y for OBJ/OFF/PLY scans, the common
    convention) and the front view looking along −(the next axis): right = up × depth."""
    centred = positions - positions.mean(axis=0)
    up = AXES[up_axis]
    depth = AXES[{"x": "z", "y": "z", "z": "y"}[up_axis]] * (-1.0 if up_axis == "z" else 1.0)
    right = np.cross(up, depth)
    return centred, right, up, depth


def draw_view(ax, centred, tris, values, vmax, cones, dot_scale, frame, flip, title, neutral=False):
    right, up, depth = frame
    if flip:  # the back view: turned half way round the up axis
        right, depth = -right, -depth
    x, y, z = centred @ right, centred @ up, centred @ depth
    # Painter's algorithm with Lambert shading: far triangles first.
    p = centred[tris]
    normals = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True) + 1e-300
    facing = normals @ depth
    order = np.argsort(z[tris].mean(axis=1))
    if neutral:
        colour = np.tile(np.array([0.85, 0.85, 0.85, 1.0]), (len(tris), 1))
    else:
        colour = plt.get_cmap("RdBu_r")(0.5 + 0.5 * np.clip(values[tris].mean(axis=1) / vmax, -1, 1))
    shade = 0.35 + 0.65 * np.abs(facing)
    colour[:, :3] *= shade[:, None]
    polys = np.stack([x[tris], y[tris]], axis=-1)[order]
    ax.add_collection(PolyCollection(polys, facecolors=colour[order], edgecolors="none", antialiased=False))
    # Cones on the visible side: vertex normal towards the viewer. Never clipped by the axes.
    if len(cones):
        vn = np.zeros_like(centred)
        for k in range(3):
            np.add.at(vn, tris[:, k], normals)
        vis = cones[(vn[cones["vertex"]] @ depth) > 0]
        if len(vis):
            v = vis["vertex"]
            size = dot_scale * np.abs(vis["angle"]) / np.pi
            col = np.where(vis["angle"] > 0, "#d62728", "#1f77b4")
            ax.scatter(x[v], y[v], s=size, c=col, edgecolors="black", linewidths=0.6, zorder=3, clip_on=False)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.04)
    ax.set_axis_off()
    ax.set_title(title, fontsize=9)


def dot_scale_for(cones):
    """Dot area per π of |angle|: 250 for a few cones, smaller when many share the picture so
    that they stay apart, and no dot larger than a cone of 2π at that scale."""
    n = max(len(cones), 1)
    return 250.0 / max(1.0, np.sqrt(n / 16.0))


def up_axis_of(f, requested):
    if requested != "auto":
        return requested
    # OBJ, OFF and PLY scans are y-up by convention; STL (CAD, 3D printing) and Gmsh are z-up.
    ext = os.path.splitext(str(f.attrs["input_path"]))[1].lower()
    return "z" if ext in (".stl", ".msh") else "y"


def render_mesh(f, field, path, dpi=110, up="auto"):
    pos = f["/mesh/positions"][...]
    tris = f["/mesh/triangles"][...]
    values = f["/fields/" + field][...]
    measure = field in ("mu", "final_mu")  # a measure: its atoms as dots on a neutral mesh
    if measure:
        nz = np.nonzero(values)[0]
        cones = np.zeros(len(nz), dtype=[("vertex", "i4"), ("angle", "f8")])
        cones["vertex"], cones["angle"] = nz, values[nz]
    else:
        cones = f["/cones/final"][...] if field.startswith("final") else f["/cones/raw"][...]
    # Colour limits: symmetric, at the 98th percentile of |value|; the colour bar says when
    # that clips the field's range.
    lo, hi = float(values.min()), float(values.max())
    vmax = max(np.percentile(np.abs(values), 98), 1e-12)
    clipped = max(abs(lo), abs(hi)) > vmax * (1 + 1e-9)
    centred, right, up_vec, depth = view_frame(pos, up_axis_of(f, up))
    # The figure's height follows the views' aspect, so a long, low mesh leaves no empty band.
    width, height = np.ptp(centred @ right), np.ptp(centred @ up_vec)
    aspect = min(max(height / max(width, 1e-300), 0.25), 2.0)
    fig, axes = plt.subplots(1, 2, figsize=(9, 0.8 + 3.4 * aspect), dpi=dpi)  # each view ≈ 3.4 in wide
    scale = dot_scale_for(cones)
    for ax, flip, name in zip(axes, (False, True), ("front", "back")):
        draw_view(ax, centred, tris, values, vmax, cones, scale, (right, up_vec, depth), flip, name, neutral=measure)
    if not measure:
        sm = plt.cm.ScalarMappable(cmap="RdBu_r", norm=plt.Normalize(-vmax, vmax))
        fig.colorbar(sm, ax=axes, shrink=0.8, label=field.replace("_", " "))
        note = "colours clipped at ±%.3g (the field ranges over %.3g … %.3g)" % (vmax, lo, hi) if clipped else \
            "colour range ±%.3g (the field ranges over %.3g … %.3g)" % (vmax, lo, hi)
        fig.text(0.45, 0.01, note, ha="center", fontsize=8)
    a = f.attrs
    p = f["/parameters"].attrs
    what = "%s as dots (red > 0, blue < 0, area ∝ |μ|)" % field if measure else "%d cone%s" % (
        len(cones), "" if len(cones) == 1 else "s")
    fig.suptitle("%s   λ = %g, %s: %s, angle sum %.3gπ, Σ|angle| %.3gπ, energy %.4g" % (
        os.path.basename(str(a["input_path"])), p["lambda"], p["variant"], what,
        cones["angle"].sum() / np.pi if len(cones) else 0.0,
        np.abs(cones["angle"]).sum() / np.pi if len(cones) else 0.0,
        f["/energies"].attrs["final" if field.startswith("final") else "optimum"]), fontsize=10)
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)


def render_convergence(f, path, dpi=110):
    h = f["/history"][...]
    res = np.maximum(np.maximum(h["r_state"], h["r_adjoint"]), h["r_control"])
    it = np.arange(len(h))
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5.5), dpi=dpi, sharex=True)
    a1.semilogy(it, np.maximum(res, 1e-18), "k.-", lw=1, ms=4)
    a1.set_ylabel("residual ‖F‖∞")
    # The active-point solver (stage 3 in every record) has support updates, not Newton steps
    # under a γ continuation: its own labels and no γ bands.
    pdap = len(h) > 0 and bool(np.all(h["stage"] == 3))
    a2.plot(it, h["num_positive"], "r.-", lw=1, ms=4, label="atoms μ > 0" if pdap else "|A⁺|")
    a2.plot(it, h["num_negative"], "b.-", lw=1, ms=4, label="atoms μ < 0" if pdap else "|A⁻|")
    # A log-like axis only where the counts span decades; small counts read best as integers.
    if max(h["num_positive"].max(initial=0), h["num_negative"].max(initial=0)) > 20:
        a2.set_yscale("symlog", linthresh=10)
    else:
        a2.yaxis.set_major_locator(plt.MaxNLocator(integer=True))
        a2.set_ylim(bottom=-0.5)
    a2.set_ylabel("support size" if pdap else "active-set size")
    a2.set_xlabel("active-point iteration" if pdap else "Newton iteration (all stages)")
    a2.legend(loc="upper right", fontsize=8)
    a2.xaxis.set_major_locator(plt.MaxNLocator(integer=True))
    if pdap:
        fig.suptitle("Active-point solver: residual and support per iteration (one factorisation of A)", fontsize=10)
        fig.tight_layout()
        fig.savefig(path, bbox_inches="tight")
        plt.close(fig)
        return
    # One shaded band per γ; Stage II last. Several components (doc/components.md): their
    # solves one after another, each with its own bands, a line between them.
    several = "component" in h.dtype.names and len(set(h["component"])) > 1
    comp = h["component"] if several else np.zeros(len(h), dtype=int)
    keys = list(zip(comp, h["stage"], h["gamma"]))
    bands = sum(1 for k in range(len(keys)) if k == 0 or keys[k] != keys[k - 1])
    # Many bands (a long continuation, e.g. bunny00's 27): labels upright would overlap where
    # the bands are a step or two wide, so they stand vertically.
    upright = bands <= 10
    start = 0
    for k in range(1, len(keys) + 1):
        if k == len(keys) or keys[k] != keys[start]:
            c, stage, gamma = keys[start]
            if several and start > 0 and comp[start] != comp[start - 1]:
                for ax in (a1, a2):
                    ax.axvline(start - 0.5, color="k", lw=0.8)
            for ax in (a1, a2):
                ax.axvspan(start - 0.5, k - 0.5, color=("#eeeeee" if len(set(keys[:start])) % 2 else "#dde8f5"), zorder=0)
            label = "II" if stage == 2 else "%.0e" % gamma
            if several:
                label = ""  # too many bands to label; the lines separate the components
            a1.text((start + k - 1) / 2, 1.02, label, transform=a1.get_xaxis_transform(), ha="center", va="bottom",
                    fontsize=7 if upright else 6, rotation=0 if upright else 90)
            start = k
    if several:
        fig.suptitle("Moreau–Yosida continuation and exact Stage II of each of %d components (one after another)"
                     % len(set(comp)), fontsize=10)
    else:
        fig.suptitle("Moreau–Yosida continuation (γ above each band) and exact Stage II", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)


def render_budget(f, path, dpi=110):
    """Cones against RMS u of the whole budget search: λ path, bisection, reweighted rounds, greedy."""
    b = f["/budget"]
    p = b["path"][...]
    g = b["greedy"][...]
    fig, ax = plt.subplots(figsize=(8.0, 4.6))  # the legend sits to the right of the axes
    for origin, marker, label in ((0, "o", "λ path"), (1, "s", "bisection"), (2, "D", "deep (--cones)"),
                                  (3, "P", "reweighted measure norm")):
        sel = p[p["origin"] == origin]
        if len(sel):
            ax.scatter(sel["rms_u"], sel["final_cones"], marker=marker, label=label, zorder=3)
    # One label per place: candidates that land on the same point (closed surfaces sit on a
    # plateau for large λ) share it ("λ = 0.125, 0.25"); labels of nearby points alternate sides.
    places = {}
    for row in p:
        key = (round(float(np.log10(max(row["rms_u"], 1e-300))), 2), int(row["final_cones"]))
        places.setdefault(key, (row["rms_u"], row["final_cones"], []))[2].append(row["lambda"])
    labels = []
    for x, y, lams in sorted(places.values(), key=lambda t: (t[0], t[1])):
        text = "λ=" + ", ".join("%.3g" % v for v in sorted(set(lams), reverse=True)[:3]) + ("…" if len(set(lams)) > 3 else "")
        labels.append((x, y, text))
    if len(g):
        ok = g[g["accepted"] == 1]
        bad = g[g["accepted"] == 0]
        labelled = False
        for start in sorted(set(zip(ok["start_candidate"].tolist(), ok["start_raw"].tolist()))):
            run = ok[(ok["start_candidate"] == start[0]) & (ok["start_raw"] == start[1])]
            ax.plot(run["rms_u"], run["cones"], "^-", color="tab:green", ms=4,
                    label=None if labelled else "greedy removal (one line per start)", zorder=3)
            labelled = True
        if len(bad):
            ax.scatter(bad["rms_u"], bad["cones"], marker="x", color="tab:red", label="greedy: rejected", zorder=3)
    kind = b.attrs["kind"]
    bound = float(b.attrs["bound"])
    if kind == "max_rms_u":
        ax.axvline(bound, color="grey", ls="--", lw=1, label="bound RMS u = %g" % bound)
    else:
        ax.axhline(bound, color="grey", ls="--", lw=1, label="budget N = %d" % int(bound))
    ax.scatter([float(b.attrs["final_rms_u"])], [int(b.attrs["final_cones"])], s=160, facecolors="none",
               edgecolors="k", lw=1.5, label="result", zorder=4)
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=10)  # greedy runs start from hundreds of raw cones
    ax.set_ylim(bottom=0)
    ax.set_xlabel("RMS log scale factor √(∫u² dA) (unit-area mesh)")
    ax.set_ylabel("final cones (merged, re-optimised)")
    ax.set_title("cone budget (%s ≤ %g)" % ("RMS u" if kind == "max_rms_u" else "cones", bound), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)  # outside: never over data
    fig.tight_layout()
    place_labels(fig, ax, labels)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)


def place_labels(fig, ax, labels):
    """Puts each (x, y, text) label beside its point at the first of a few offsets where it
    overlaps no label placed before it and stays inside the axes (greedy, in display
    coordinates); if none is free, the least crowded one."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    inside = ax.get_window_extent(renderer)
    offsets = [(4, 4, "left"), (4, -9, "left"), (-4, 4, "right"), (-4, -9, "right"), (4, 13, "left"), (4, -18, "left"),
               (-4, 13, "right"), (-4, -18, "right"), (10, -3, "left"), (-10, -3, "right")]
    placed = []
    for x, y, text in labels:
        best, best_overlap = None, None
        for dx, dy, ha in offsets:
            a = ax.annotate(text, (x, y), fontsize=6, xytext=(dx, dy), textcoords="offset points", ha=ha)
            box = a.get_window_extent(renderer)
            overlap = sum(max(0, min(box.x1, o.x1) - max(box.x0, o.x0)) * max(0, min(box.y1, o.y1) - max(box.y0, o.y0))
                          for o in placed)
            if box.x0 < inside.x0 or box.x1 > inside.x1 or box.y0 < inside.y0 or box.y1 > inside.y1:
                overlap += box.width * box.height  # outside the axes counts as fully crowded
            if best is None or overlap < best_overlap:
                if best is not None:
                    best[0].remove()
                best, best_overlap = (a, box), overlap
            else:
                a.remove()
            if overlap == 0:
                break
        placed.append(best[1])


def main(argv):
    ap = argparse.ArgumentParser(prog="madcones-render", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--version", action="version", version=version_text("madcones-render"))
    ap.add_argument("results", help="madcones results file (.h5)")
    ap.add_argument("--output", help="output prefix (default: results file without .h5)")
    ap.add_argument("--field", default="final_log_scale_factor",
                    help="per-vertex field of /fields to colour by (default: final_log_scale_factor)")
    ap.add_argument("--dpi", type=int, default=110, help="resolution (default 110; 9×4.6 inch figures)")
    ap.add_argument("--up", choices=["auto", "x", "y", "z"], default="auto",
                    help="the mesh's up axis in the pictures (auto: y for OBJ/OFF/PLY, z for STL/MSH)")
    ap.add_argument("--mesh-png", help="path of the mesh picture (default: PREFIX.mesh.png)")
    ap.add_argument("--convergence-png", help="path of the convergence plot (default: PREFIX.convergence.png)")
    ap.add_argument("--budget-png", help="path of the budget plot (default: PREFIX.budget.png if /budget exists)")
    a = ap.parse_args(argv)
    prefix = a.output or (a.results[:-3] if a.results.endswith(".h5") else a.results)
    mesh_png = a.mesh_png or prefix + ".mesh.png"
    conv_png = a.convergence_png or prefix + ".convergence.png"
    budget_png = None
    try:
        with h5py.File(a.results, "r") as f:
            if f.attrs.get("format") != "madcones-results":
                raise ValueError("not a madcones results file")
            if "/fields/" + a.field not in f:
                raise ValueError("no field /fields/" + a.field)
            render_mesh(f, a.field, mesh_png, a.dpi, a.up)
            render_convergence(f, conv_png, a.dpi)
            if "/budget" in f:
                budget_png = a.budget_png or prefix + ".budget.png"
                render_budget(f, budget_png, a.dpi)
    except (OSError, ValueError, KeyError) as e:
        print("madcones-render: error: %s: %s" % (a.results, e), file=sys.stderr)
        return 1
    print(mesh_png)
    print(conv_png)
    if budget_png:
        print(budget_png)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
