#!/usr/bin/python3
"""madcones-study-plot: plots of a madcones study file (HDF5, format madcones-study, version 1).

  madcones-study-plot STUDY.h5 [--iterations-png FILE] [--energy-png FILE] [--cones-png FILE]

Mode "levels" (mesh-independence study):
  iterations: Stage II iterations, total linear solves and the largest Newton step count of
              one γ against the mean edge length h (log h axis);
  energy:     the optimum's energy and objective against h, and their successive differences
              |E_k − E_{k+1}| on log-log axes with the fitted rate p (|E_k − E_{k+1}| ≈ C h^p).
Mode "lambda" (λ sweep):
  cones:      raw and final cone counts against λ, and the final energy and total cone angle
              against λ (the paper's Figs. 13–14).
Default file names: STUDY without ".h5" + ".iterations.png" / ".energy.png" / ".cones.png".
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
    b.plot(lam, s["total_angle_final_over_pi"], "s--", color="C3", label="total |angle| / π")
    b.set_ylabel("total |cone angle| / π", color="C3")
    a2.grid(True, which="both", alpha=0.3)
    a = f.attrs
    fig.suptitle("%s (%s, %d vertices), variant %s" % (os.path.basename(a["source"]), a["source_kind"], a.get("vertices", 0),
                                                       a.get("variant", "?")), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description="plots of a madcones-study file")
    ap.add_argument("study")
    ap.add_argument("--iterations-png")
    ap.add_argument("--energy-png")
    ap.add_argument("--cones-png")
    a = ap.parse_args()
    base = a.study[:-3] if a.study.endswith(".h5") else a.study
    with h5py.File(a.study, "r") as f:
        if f.attrs.get("format") != "madcones-study" or f.attrs.get("format_version") != 1:
            sys.exit("madcones-study-plot: %s: not a madcones-study file of version 1" % a.study)
        s = f["/summary"][...]
        if f.attrs["mode"] == "levels":
            plot_iterations(f, s, a.iterations_png or base + ".iterations.png")
            plot_energy(f, s, a.energy_png or base + ".energy.png")
        elif f.attrs["mode"] == "lambda":
            plot_cones(f, s, a.cones_png or base + ".cones.png")
        else:
            sys.exit("madcones-study-plot: %s: unknown mode %s" % (a.study, f.attrs["mode"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
