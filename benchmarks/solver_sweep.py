#!/usr/bin/python3
"""Both convex solvers on every mesh of a directory, default options: objective, certificate,
solves and time of `--solver ssn` and `--solver pdap`, and the worst relative difference of
the objectives. A benchmark (timings), not a test.
    benchmarks/solver_sweep.py MADCONES MESH_DIR [--timeout S] [--variant V]"""
import argparse
import os
import sys

from madcones_run import mesh_files, run_json


def run(madcones, mesh, solver, timeout, variant):
    # 3: not converged (results still written, flagged)
    return run_json(madcones, mesh, ["--solver", solver, "--variant", variant], timeout, ok_codes=(0, 3))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("madcones")
    ap.add_argument("mesh_dir")
    ap.add_argument("--timeout", type=float, default=300)
    ap.add_argument("--variant", default="auto")
    a = ap.parse_args()
    meshes = mesh_files(a.mesh_dir)
    worst, rows = 0.0, 0
    print("%-34s %8s %6s  %-22s %-22s %9s" % ("mesh", "V", "cones", "ssn solves/s/gap", "pdap solves/s/gap", "rel diff"))
    for m in meshes:
        s, es = run(a.madcones, m, "ssn", a.timeout, a.variant)
        p, ep = run(a.madcones, m, "pdap", a.timeout, a.variant)
        name = os.path.basename(m)
        if s is None or p is None:
            if es and ep and es == ep:
                continue  # refused by both (invalid mesh): not a solver comparison
            print("%-34s ssn: %s | pdap: %s" % (name, es or "ok", ep or "ok"))
            continue
        diff = abs(p["objective"] - s["objective"]) / max(abs(s["objective"]), 1e-300)
        worst = max(worst, diff)
        rows += 1
        print("%-34s %8d %6d  %5d %7.2f %8.1e  %5d %7.2f %8.1e  %9.1e%s" % (
            name, s["vertices"], s["cones"], s["linear_solves"], s.get("solve_seconds", s["seconds"]), s["relative_duality_gap"],
            p["linear_solves"], p.get("solve_seconds", p["seconds"]), p["relative_duality_gap"], diff,
            "" if p["converged"] and s["converged"] else "  (not converged: ssn %s, pdap %s)" % (s["converged"], p["converged"])))
        sys.stdout.flush()
    print("%d meshes compared; worst relative objective difference %.1e" % (rows, worst))


if __name__ == "__main__":
    main()
