#!/usr/bin/python3
"""Reads every dataset and attribute that doc/results-file.md documents from a madcones
results file and checks shapes, types and consistency; checks that the XDMF beside it names
only datasets that exist, with the shapes it states. Exit status 0 if all is well."""
import os
import re
import sys

import h5py
import numpy as np

errors = []


def check(cond, what):
    if not cond:
        errors.append(what)


def main(h5_path, xdmf_path):
    f = h5py.File(h5_path, "r")
    for a in ["format", "format_version", "madcones_version", "git_hash", "command_line", "input_path",
              "input_hash_fnv1a64", "created", "sign_convention"]:
        check(a in f.attrs, "root attribute " + a)
    check(f.attrs["format"] == "madcones-results", "format name")
    check(isinstance(f.attrs["command_line"], str), "command_line is str")
    pos = f["/mesh/positions"][...]
    tri = f["/mesh/triangles"][...]
    n, m = pos.shape[0], tri.shape[0]
    check(pos.shape == (n, 3) and pos.dtype == np.float64, "positions n×3 float64")
    check(tri.shape == (m, 3) and tri.dtype == np.int32, "triangles m×3 int32")
    check(tri.min() >= 0 and tri.max() < n, "triangle indices in range")
    check(f["/mesh/positions_unit_area"].shape == (n, 3), "unit-area positions")
    for a in ["vertices", "triangles", "euler_characteristic", "genus", "boundary_loops", "length_scale_to_unit_area",
              "index_base"]:
        check(a in f["/mesh"].attrs, "mesh attribute " + a)
    check(f["/mesh"].attrs["vertices"] == n, "vertex count attribute")
    for a in ["lambda", "variant", "backend", "steps", "cone_tolerance", "reoptimize", "angle_lower", "angle_upper"]:
        check(a in f["/parameters"].attrs, "parameter " + a)
    fields = ["log_scale_factor", "u_paper", "mu", "phi", "boundary_curvature", "angle_defect",
              "final_log_scale_factor", "final_mu"]
    for name in fields:
        d = f["/fields/" + name]
        check(d.shape == (n,) and d.dtype == np.float64, "field %s shape" % name)
        check(d.compression == "gzip", "field %s compressed" % name)
    ls, u = f["/fields/log_scale_factor"][...], f["/fields/u_paper"][...]
    check(np.array_equal(ls, -u), "log scale factor = -u_paper")
    for t in ["raw", "merged", "final"]:
        c = f["/cones/" + t][...]
        check(c.dtype.names == ("vertex", "angle"), "cone table %s fields" % t)
        check(f["/cones/" + t].attrs["count"] == len(c), "cone table %s count" % t)
        check(len(c) == 0 or (c["vertex"].min() >= 0 and c["vertex"].max() < n), "cone vertices in range (%s)" % t)
    raw = f["/cones/raw"][...]
    mu = f["/fields/mu"][...]
    check(np.allclose(mu[raw["vertex"]], raw["angle"], rtol=0, atol=0), "raw cones = nonzero mu")
    members, offsets = f["/cones/clusters/members"][...], f["/cones/clusters/offsets"][...]
    check(offsets[0] == 0 and offsets[-1] == len(members), "cluster offsets")
    check(len(offsets) - 1 == len(f["/cones/merged"][...]), "one merged cone per cluster")
    for a in ["objective", "optimum", "merged", "final"]:
        check(a in f["/energies"].attrs, "energy " + a)
    cert = f["/certificate"].attrs
    for a in ["primal", "dual", "duality_gap", "duality_gap_naive", "relative_duality_gap", "fenchel_young",
              "state_residual", "adjoint_residual", "control_residual", "kkt_residual", "converged"]:
        check(a in cert, "certificate " + a)
    check(abs(cert["primal"] - f["/energies"].attrs["objective"]) == 0, "objective = primal")
    h = f["/history"][...]
    cols = ["stage", "gamma", "iteration", "r_state", "r_adjoint", "r_control", "num_positive", "num_negative",
            "changes", "step_norm", "step_length", "solve_seconds", "elapsed_seconds"]
    check(list(h.dtype.names) == cols, "history columns")
    check(len(h) > 0 and h["stage"][-1] in (1, 2), "history rows")
    for a in ["total_seconds", "solve_seconds", "linear_solver_seconds", "linear_solves", "backend"]:
        check(a in f["/timings"].attrs, "timing " + a)

    # XDMF: every HDF DataItem names an existing dataset with the stated dimensions.
    text = open(xdmf_path).read()
    items = re.findall(r'<DataItem([^>]*)>\s*([^<]+?)\s*</DataItem>', text)
    check(len(items) >= 2 + len(fields), "XDMF data items (%d)" % len(items))
    names = set(re.findall(r'Attribute[^>]*Name="([^"]+)"', text))
    check(set(fields) <= names, "XDMF attributes " + ",".join(sorted(set(fields) - names)))
    for attrs, ref in items:
        fname, _, path = ref.partition(":")
        check(os.path.basename(fname) == os.path.basename(h5_path), "XDMF refers to " + fname)
        check(path in f, "XDMF dataset %s exists" % path)
        dims = re.search(r'Dimensions="([^"]+)"', attrs)
        if path in f and dims:
            check(tuple(int(x) for x in dims.group(1).split()) == f[path].shape, "XDMF shape of " + path)
    for e in errors:
        print("FAIL:", e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
