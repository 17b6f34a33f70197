#!/usr/bin/python3
"""madcones-study-plot: plots of a madcones study file (HDF5, format madcones-study, version 2).

  madcones-study-plot STUDY.h5 [--iterations-png FILE] [--energy-png FILE] [--cones-png FILE]
                     [--regularizers-png FILE]

Mode "levels" (mesh-independence study):
  iterations: Stage II iterations, total linear solves and the largest Newton step count of
              one γ against the mean edge length h (log h axis);
  energy:     the optimum's energy and objective against h, and their successive differences
              |E_k − E_{k+1}| on log-log axes with the fitted rate p (|E_k − E_{k+1}| ≈ C h^p).
Mode "lambda" (λ sweep):
  cones:      raw and final cone counts against λ, and the final energy and total cone angle
              against λ (the paper's Figs. 13–14).
Mode "regularizers" (Fig. 8):
  regularizers: the two tessellations (rows) × measure norm and L¹ function (columns): the
              surface seen from one direction (front-facing triangles, depth-sorted, so exact on
              convex surfaces), every vertex carrying curvature drawn as a dot, area ∝ |μ|,
              red positive, blue negative; the panel title has the measured numbers.
Default file names: STUDY without ".h5" + ".iterations.png" / ".energy.png" / ".cones.png" /
".regularizers.png".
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



def version_text(prog):
    """What --version prints; the build fills in the version and git commit."""
    import matplotlib
    return "%s @PROJECT_VERSION@ (git @MADCONES_GIT_HASH@)\nPython %s, numpy %s, h5py %s, matplotlib %s" % (
        prog, sys.version.split()[0], np.__version__, h5py.__version__, matplotlib.__version__)

def fit_rate(h, x):
    """Least-squares p, C of |x_k − x_{k+1}| = C h_k^p (as the C++ side computes it)."""
    d = np.abs(np.diff(x))
    hk = h[:-1]
    ok = np.isfinite(d) & (d > 0)
    if ok.sum() < 2:
        return np.nan, np.nan
    p, logc = np.polyfit(np.log(hk[ok]), np.log(d[ok]), 1)
    return p, np.exp(logc)


def title_of(f):
    a = f.attrs
    return "%s (%s), variant %s, λ = %g" % (os.path.basename(a["source"]), a["source_kind"], a.get("variant", "?"),
                                            a["lambda"])


def plot_iterations(f, s, path):
    h = s["h_mean"]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(h, s["linear_solves"], "o-", label="linear solves (total)")
    ax.plot(h, s["stage2_iterations"], "s-", label="Stage II iterations")
    ax.plot(h, s["max_newton_per_gamma"], "^-", label="max Newton steps per γ")
    for hk, v in zip(h, s["vertices"]):
        ax.annotate("%d" % v, (hk, 1.0), xycoords=("data", "axes fraction"), textcoords="offset points",
                    xytext=(0, -10), ha="center", fontsize=7, color="grey")
    ax.set_xscale("log")
    ax.invert_xaxis()
    ax.set_ylim(0, 1.15 * max(s["linear_solves"].max(), 1))
    ax.set_xlabel("mean edge length h (unit-area mesh); grey: vertices")
    ax.set_ylabel("count")
    sm = f["/summary"].attrs
    ax.set_title("%s\nspread: solves %.0f%%, Stage II %.0f%%" % (
        title_of(f), 100 * sm["linear_solves_spread"], 100 * sm["stage2_iterations_spread"]), fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="center right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_energy(f, s, path):
    h = s["h_mean"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2))
    a1.plot(h, s["energy_raw"], "o-", label="energy of the optimum")
    a1.plot(h, s["energy_final"], "s--", label="energy, final cones")
    a1.plot(h, s["objective"], "^-", label="objective (energy + λ Σ|φ|)")
    a1.set_xscale("log")
    a1.invert_xaxis()
    a1.set_xlabel("mean edge length h")
    a1.set_title("values", fontsize=9)
    a1.grid(True, which="both", alpha=0.3)
    a1.legend(fontsize=8)
    for key, marker, label in (("energy_raw", "o", "energy"), ("objective", "^", "objective")):
        d = np.abs(np.diff(s[key]))
        ok = d > 0
        if not ok.any():
            continue
        p, c = fit_rate(h, s[key])
        line, = a2.loglog(h[:-1][ok], d[ok], marker + "-", label="|Δ %s|" % label +
                          ("" if np.isnan(p) else ", rate p = %.2f" % p))
        if not np.isnan(p):
            hh = np.array([h[:-1].min(), h[:-1].max()])
            a2.loglog(hh, c * hh ** p, ":", color=line.get_color())
    a2.invert_xaxis()
    a2.set_xlabel("h of the coarser level of each pair")
    a2.set_ylabel("|x_k − x_{k+1}|")
    a2.set_title("successive differences, fit C h^p (dotted)", fontsize=9)
    a2.grid(True, which="both", alpha=0.3)
    a2.legend(fontsize=8)
    fig.suptitle(title_of(f), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_cones(f, s, path):
    lam = s["lambda"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2))
    a1.plot(lam, s["cones_raw"], "o-", label="raw cones (support of the optimum)")
    a1.plot(lam, s["cones_final"], "s-", label="final cones (merged)")
    a1.set_xscale("log")
    a1.set_yscale("symlog", linthresh=10)
    a1.set_xlabel("λ (unit-area mesh)")
    a1.set_ylabel("cones")
    a1.grid(True, which="both", alpha=0.3)
    a1.legend(fontsize=8)
    a2.plot(lam, s["energy_final"], "o-", color="C2", label="energy, final cones")
    a2.set_xscale("log")
    a2.set_xlabel("λ")
    a2.set_ylabel("energy ½∫u²", color="C2")
    b = a2.twinx()
    b.plot(lam, s["abs_angle_sum_final_over_pi"], "s--", color="C3", label="Σ|angle| / π")
    b.set_ylabel("Σ|cone angle| / π", color="C3")
    a2.grid(True, which="both", alpha=0.3)
    a = f.attrs
    fig.suptitle("%s (%s, %d vertices), variant %s" % (os.path.basename(a["source"]), a["source_kind"], a.get("vertices", 0),
                                                       a.get("variant", "?")), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def view_frame(direction):
    d = np.asarray(direction, float)
    d /= np.linalg.norm(d)
    right = np.cross([0.0, 0.0, 1.0], d)
    right /= np.linalg.norm(right)
    up = np.cross(d, right)
    return d, right, up


def draw_surface(ax, g, view, right, up):
    """Front-facing triangles of g's mesh, far to near, shaded by their facing ratio."""
    from matplotlib.collections import PolyCollection

    x = g["mesh/positions"][...]
    t = g["mesh/triangles"][...]
    a, b, c = x[t[:, 0]], x[t[:, 1]], x[t[:, 2]]
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n, axis=1)[:, None]
    facing = n @ view
    front = facing > 0
    depth = ((a + b + c) / 3 @ view)[front]
    order = np.argsort(depth)
    p2 = np.stack([x @ right, x @ up], axis=1)
    polys = p2[t[front][order]]
    shade = 0.55 + 0.4 * facing[front][order]
    ax.add_collection(PolyCollection(polys, facecolors=np.stack([shade] * 3, axis=1), edgecolors=(0, 0, 0, 0.12),
                                     linewidths=0.2))
    # Vertices on the visible side: those of at least one front-facing triangle.
    visible = np.zeros(len(x), bool)
    visible[t[front].ravel()] = True
    return p2, visible


def plot_regularizers(f, s, path):
    view, right, up = view_frame([1.0, 0.75, 0.55])
    names = {"measure_norm": "measure norm", "l1_function": "L¹ function (naive)"}
    k = int(f.attrs["concentration_k"])
    nt = int(f.attrs["tessellations"])
    fig, axes = plt.subplots(nt, 2, figsize=(9, 4.3 * nt))
    axes = np.atleast_2d(axes)
    for t in range(nt):
        for c, key in enumerate(["measure_norm", "l1_function"]):
            ax = axes[t, c]
            g = f["tessellation_%d/%s" % (t, key)]
            p2, visible = draw_surface(ax, g, view, right, up)
            cones = g["cones_raw"][...]
            v = cones["vertex"]
            mu = cones["angle"]
            show = visible[v]
            # Dot area ∝ |μ|, the same scale in every panel: a π/2 cone is a dot of 120 pt².
            ax.scatter(p2[v[show], 0], p2[v[show], 1], s=np.maximum(120 * np.abs(mu[show]) / (np.pi / 2), 2.0),
                       c=np.where(mu[show] > 0, "red", "blue"), edgecolors="black", linewidths=0.3, zorder=3)
            ax.set_aspect("equal")
            ax.autoscale_view()
            ax.set_xticks([])
            ax.set_yticks([])
            a = g.attrs
            title = "%s, tessellation %d (%d V)\n%d vertices carry μ, %d clusters, top %d: %.0f%%\nenergy %.4g, objective %.5g" % (
                names[key], t, a["vertices"], a["support"], a["clusters"], k, 100 * a["concentration"],
                a["energy_raw"], a["objective"])
            if t > 0 and "raw_matching" in g:
                m = g["raw_matching"][...]
                title += "\nmatched to tess. 0: max %.2f h, max |Δμ| %.2g" % (np.nanmax(m["match_distance_over_h"]),
                                                                          np.nanmax(np.abs(m["angle_difference"])))
            ax.set_title(title, fontsize=8)
    a = f.attrs
    fig.suptitle("%s (%s), λ = %g: where the curvature μ sits (dot area ∝ |μ|; red > 0, blue < 0)" % (
        os.path.basename(a["source"]), a["source_kind"], a["lambda"]), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(prog="madcones-study-plot", description="plots of a madcones-study file (doc/study.md)",
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--version", action="version", version=version_text("madcones-study-plot"))
    ap.add_argument("study", help="study file written by madcones-study --output PREFIX (PREFIX.h5)")
    ap.add_argument("--iterations-png", help="levels: path of the iteration-count plot (default: PREFIX.iterations.png)")
    ap.add_argument("--energy-png", help="levels: path of the energy-convergence plot (default: PREFIX.energy.png)")
    ap.add_argument("--cones-png", help="lambda: path of the cones-against-λ plot (default: PREFIX.cones.png)")
    ap.add_argument("--regularizers-png", help="regularizers: path of the support picture (default: PREFIX.regularizers.png)")
    a = ap.parse_args()
    base = a.study[:-3] if a.study.endswith(".h5") else a.study
    with h5py.File(a.study, "r") as f:
        if f.attrs.get("format") != "madcones-study" or f.attrs.get("format_version") != 2:
            sys.exit("madcones-study-plot: %s: not a madcones-study file of version 2" % a.study)
        s = f["/summary"][...]
        if f.attrs["mode"] == "levels":
            plot_iterations(f, s, a.iterations_png or base + ".iterations.png")
            plot_energy(f, s, a.energy_png or base + ".energy.png")
        elif f.attrs["mode"] == "lambda":
            plot_cones(f, s, a.cones_png or base + ".cones.png")
        elif f.attrs["mode"] == "regularizers":
            plot_regularizers(f, s, a.regularizers_png or base + ".regularizers.png")
        else:
            sys.exit("madcones-study-plot: %s: unknown mode %s" % (a.study, f.attrs["mode"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
