#!/usr/bin/python3
"""Cone budgets on every mesh of a directory: `madcones MESH --max-rms-u R` and `--cones N`
for each N, with one convex solver, default options otherwise. Prints one Markdown row per
mesh (final cones, RMS u and seconds of each budget, `seconds` of `--json`: reading, every
candidate and the greedy; no output files). A benchmark (timings), not a test.
    benchmarks/budget_sweep.py MADCONES MESH_DIR [--solver pdap] [--rms 0.2] [--cones 8,16,32] [--timeout S]"""
import argparse
import os

from madcones_run import mesh_files, run_json


def run(madcones, mesh, solver, budget, timeout):
    # 4: the budget could not be met (the closest candidate written)
    return run_json(madcones, mesh, ["--solver", solver] + budget, timeout, ok_codes=(0, 4))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("madcones")
    ap.add_argument("mesh_dir")
    ap.add_argument("--solver", default="pdap")
    ap.add_argument("--rms", type=float, default=0.2)
    ap.add_argument("--cones", default="8,16,32")
    ap.add_argument("--timeout", type=float, default=1200)
    a = ap.parse_args()
    counts = [int(c) for c in a.cones.split(",") if c]
    meshes = mesh_files(a.mesh_dir)
    head = "| mesh | V | --max-rms-u %g: cones, RMS u, s | " % a.rms + " | ".join("--cones %d: RMS u, s" % c for c in counts) + " |"
    print(head)
    print("|---|---:|" + "---|" * (1 + len(counts)))
    for m in meshes:
        cells, vertices = [], "?"
        for budget in [["--max-rms-u", str(a.rms)]] + [["--cones", str(c)] for c in counts]:
            d, err = run(a.madcones, m, a.solver, budget, a.timeout)
            if d is None:
                cells.append(err)
                continue
            vertices = d.get("vertices", vertices)
            met = "" if d.get("budget_met", True) else " (not met)"
            if budget[0] == "--max-rms-u":
                cells.append("%d, %.4f, %.2f%s" % (d["cones_final"], d["rms_u_final"], d["seconds"], met))
            else:
                cells.append("%.3f, %.2f%s" % (d["rms_u_final"], d["seconds"], met))
        print("| %s | %s | %s |" % (os.path.splitext(os.path.basename(m))[0], vertices, " | ".join(cells)), flush=True)


if __name__ == "__main__":
    main()
