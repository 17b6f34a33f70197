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


def check_budget(f, n):
    """The /budget group of a --max-rms-u / --cones run, and its RMS u recomputed from the
    final log scale factor on the unit-area mesh (lumped mass from the triangles)."""
    b = f["/budget"]
    for a in ["kind", "bound", "met", "winner", "winner_from_greedy", "winner_from_raw_support", "winner_lambda",
              "final_cones", "final_rms_u", "reason", "seconds"]:
        check(a in b.attrs, "budget attribute " + a)
    p = b["path"][...]
    check(list(p.dtype.names) == ["origin", "lambda", "raw_cones", "final_cones", "energy", "rms_u", "raw_rms_u",
                                  "abs_angle_sum_over_pi", "objective", "duality_gap", "relative_duality_gap",
                                  "converged", "warm_start", "linear_solves", "factorizations", "seconds", "meets_budget"],
          "budget path columns")
    check(len(p) > 0 and 0 <= b.attrs["winner"] < len(p), "budget winner indexes the path")
    check(np.all(np.abs(p["relative_duality_gap"]) <= 1e-9), "every candidate certified")
    g = b["greedy"][...]
    check(list(g.dtype.names) == ["start_candidate", "start_raw", "removed", "removed_vertex", "removed_angle", "cones",
                                  "energy", "rms_u", "abs_angle_sum_over_pi", "accepted", "seconds"],
          "budget greedy columns")
    final = f["/cones/final"][...]
    check(b.attrs["final_cones"] == len(final), "budget final cones = /cones/final")
    pos = f["/mesh/positions_unit_area"][...]
    tri = f["/mesh/triangles"][...]
    area = 0.5 * np.linalg.norm(np.cross(pos[tri[:, 1]] - pos[tri[:, 0]], pos[tri[:, 2]] - pos[tri[:, 0]]), axis=1)
    mass = np.zeros(n)
    for k in range(3):
        np.add.at(mass, tri[:, k], area / 3)
    u = f["/fields/final_log_scale_factor"][...]
    if f["/mesh"].attrs["boundary_loops"] == 0 or f["/parameters"].attrs["variant"] != "dirichlet":
        u = u - mass @ u / mass.sum()
    rms = np.sqrt(mass @ (u * u) / mass.sum())
    check(abs(rms - b.attrs["final_rms_u"]) <= 1e-9 * max(1.0, rms), "budget RMS u recomputed (%g vs %g)"
          % (rms, b.attrs["final_rms_u"]))
    if b.attrs["kind"] == "max_rms_u" and b.attrs["met"]:
        check(b.attrs["final_rms_u"] <= b.attrs["bound"], "RMS bound met")
    if b.attrs["kind"] == "max_cones" and b.attrs["met"]:
        check(len(final) <= b.attrs["bound"], "cone budget met")


def check_flattening(f, n, m):
    """/flattening: shapes, every corner's UV vertex belongs to that corner's mesh vertex, seam
    sides of equal length, and the per-face log area recomputed from uv and the unit-area mesh."""
    g = f["/flattening"]
    for a in ["flipped", "seam_edges", "uv_vertices", "valid", "problem", "log_area_rms", "log_area_std", "log_area_max",
              "qc_rms", "qc_mean", "qc_max", "seam_mismatch", "angle_error", "cone_angle_error", "seconds"]:
        check(a in g.attrs, "flattening attribute " + a)
    uv, wv, cu = g["uv"][...], g["uv_vertex"][...], g["corner_uv"][...]
    tri = f["/mesh/triangles"][...]
    check(uv.shape == (g.attrs["uv_vertices"], 2) and wv.shape == (len(uv),), "uv and uv_vertex shapes")
    check(cu.shape == (m, 3) and cu.min() >= 0 and cu.max() < len(uv), "corner_uv shape and range")
    check(np.array_equal(wv[cu], tri), "each corner's UV vertex belongs to its mesh vertex")
    seams = g["seam_edges"][...]
    check(seams.shape == (g.attrs["seam_edges"], 2), "seam_edges shape")
    pos = f["/mesh/positions_unit_area"][...]
    area = 0.5 * np.linalg.norm(np.cross(pos[tri[:, 1]] - pos[tri[:, 0]], pos[tri[:, 2]] - pos[tri[:, 0]]), axis=1)
    q = uv[cu]
    uv_area = 0.5 * ((q[:, 1, 0] - q[:, 0, 0]) * (q[:, 2, 1] - q[:, 0, 1]) - (q[:, 1, 1] - q[:, 0, 1]) * (q[:, 2, 0] - q[:, 0, 0]))
    check(abs(np.abs(uv_area).sum() - area.sum()) <= 1e-9, "layout area = unit-area mesh's")
    check(int(np.sum(uv_area <= 0)) == g.attrs["flipped"], "flipped count")
    la = g["log_area_distortion"][...]
    check(np.allclose(la, np.log(np.abs(uv_area) / area), atol=1e-9), "log area distortion recomputed")
    check(np.all(g["conformal_distortion"][...] >= 1 - 1e-9), "σ₁/σ₂ ≥ 1")
    # Both sides of every seam edge: the same length in the layout (relative to the mean).
    side = {}
    for t in range(m):
        for k in range(3):
            a, b = tri[t, k], tri[t, (k + 1) % 3]
            side.setdefault((min(a, b), max(a, b)), []).append(np.linalg.norm(uv[cu[t, k]] - uv[cu[t, (k + 1) % 3]]))
    lengths = [side[(min(a, b), max(a, b))] for a, b in seams]
    if lengths:
        mean = np.mean([x for pair in lengths for x in pair])
        check(all(len(p) == 2 for p in lengths), "every seam edge has two sides")
        check(max(abs(p[0] - p[1]) for p in lengths) <= 1e-9 * mean, "seam sides of equal length")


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
    for a in ["lambda", "variant", "backend", "steps", "intermediate_tolerance", "cone_tolerance", "reoptimize",
              "angle_lower", "angle_upper"]:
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
        check(c.dtype.names == ("vertex", "angle", "file_vertex"), "cone table %s fields" % t)
        check(np.array_equal(f["/mesh/file_vertex"][...][c["vertex"]], c["file_vertex"]), "cone table %s file_vertex" % t)
        check(f["/cones/" + t].attrs["count"] == len(c), "cone table %s count" % t)
        check(len(c) == 0 or (c["vertex"].min() >= 0 and c["vertex"].max() < n), "cone vertices in range (%s)" % t)
    raw = f["/cones/raw"][...]
    mu = f["/fields/mu"][...]
    check(np.allclose(mu[raw["vertex"]], raw["angle"], rtol=0, atol=0), "raw cones = nonzero mu")
    members, offsets = f["/cones/clusters/members"][...], f["/cones/clusters/offsets"][...]
    check(offsets[0] == 0 and offsets[-1] == len(members), "cluster offsets")
    merged_flag = f["/cones/clusters/merged"][...]
    for name in ["merged_vertex", "merged_angle", "radius"]:
        check(len(f["/cones/clusters/" + name][...]) == len(offsets) - 1, "one %s per cluster" % name)
    sizes = np.diff(offsets)
    expected = int(np.sum(np.where(merged_flag == 1, 1, sizes)))
    check(expected == len(f["/cones/merged"][...]), "one merged cone per merged cluster, every member of the others")
    raw = f["/cones/raw"][...]
    check(sorted(members.tolist()) == sorted(raw["vertex"].tolist()), "clusters partition the raw cones")
    for t in ["raw", "merged", "final"]:
        a = f["/cones/" + t][...]["angle"]
        attrs = f["/cones/" + t].attrs
        check(abs(attrs["angle_sum_over_pi"] - a.sum() / np.pi) <= 1e-9 * max(1.0, abs(a).sum()), t + " angle sum")
        check(abs(attrs["abs_angle_sum_over_pi"] - np.abs(a).sum() / np.pi) <= 1e-9 * max(1.0, abs(a).sum()),
              t + " |angle| sum")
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
    for a in ["total_seconds", "solve_seconds", "linear_solver_seconds", "linear_solves", "rejected_gammas",
              "inexact_gammas", "schedule_extensions", "backend"]:
        check(a in f["/timings"].attrs, "timing " + a)

    if "/budget" in f:
        check_budget(f, n)
    if "/flattening" in f:
        check_flattening(f, n, m)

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
