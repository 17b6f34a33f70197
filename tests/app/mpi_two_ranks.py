#!/usr/bin/python3
"""madcones under `mpirun -n 2` (doc/distributed.md): the distributed active-point solver (mesh
partitioned, each rank its rows and entries, MUMPS over the two ranks) gives the serial
solve's objective (to 1e-9 relative) and cones on cow, mushroom, lion-head, elephant and
mushroom's free (Neumann) boundary, one
JSON document and one copy of every message, a results file whose datasets equal the serial
run's to 1e-9 and are stored alike (each rank writes its rows of the fields through MPI-IO); what the distributed path does not cover (free cones, several components) says
so once and runs replicated, with the serial optimum; madcones-flatten reports and writes
once; --no-msh writes the same fields without the .msh; bad input and bad options exit non-zero with one error line and no files, never a hang.

Usage: mpi_two_ranks.py MPIEXEC MADCONES CGAL_MESH_DIR"""
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

mpiexec, madcones, meshes = sys.argv[1:4]
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1")
errors = []


def check(cond, what):
    if not cond:
        errors.append(what)
        print("FAILED:", what)


def run(args, ranks=None, timeout=240):
    cmd = ([mpiexec, "-n", str(ranks), "--oversubscribe"] if ranks else []) + [madcones] + args
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


with tempfile.TemporaryDirectory() as tmp:
    for name, variant in [("cow.off", "auto"), ("mushroom.off", "auto"), ("lion-head.off", "auto"), ("elephant.off", "auto"),
                          ("mushroom.off", "neumann")]:
        mesh = os.path.join(meshes, name)
        stem = name.split(".")[0] + ("" if variant == "auto" else "-" + variant)
        name = name + ("" if variant == "auto" else " --variant " + variant)
        # (--no-flatten: the distributed run does not flatten; madcones-flatten does, below)
        rc_s, out_s, err_s = run([mesh, "--variant", variant, "--solver", "pdap", "--json", "-q", "--no-flatten", "--output",
                                  f"{tmp}/s-{stem}"])
        rc_p, out_p, err_p = run([mesh, "--variant", variant, "--solver", "pdap", "--backend", "petsc", "--json", "-q",
                                  "--output", f"{tmp}/p-{stem}"], ranks=2)
        check(rc_s == 0 and rc_p == 0, f"{name}: exit statuses {rc_s} (serial), {rc_p} (2 ranks): {err_p[-400:]}")
        if rc_s or rc_p:
            continue
        s, p = json.loads(out_s), json.loads(out_p)  # one JSON document on stdout, rank 1 silent
        check(p["backend"].startswith("distributed active-point (MUMPS"),
              f"{name}: the 2-rank run's backend is {p['backend']!r}, not the distributed solver on MUMPS")
        rel = abs(s["objective"] - p["objective"]) / abs(s["objective"])
        check(rel <= 1e-9, f"{name}: objective {p['objective']} on 2 ranks, {s['objective']} serially (relative {rel:.1e})")
        sc, pc = s["final_cones"], p["final_cones"]
        check([c["vertex"] for c in sc] == [c["vertex"] for c in pc], f"{name}: different final cones")
        check(all(abs(a["angle"] - b["angle"]) <= 1e-9 for a, b in zip(sc, pc)), f"{name}: final cone angles differ")
        # Every warning once (cow.off warns about a duplicated vertex it keeps).
        lines = [l for l in err_p.splitlines() if l.startswith("madcones")]
        check(len(lines) == len(set(lines)), f"{name}: repeated messages from several ranks: {lines}")
        # Every dataset of the results file but the iteration history (whose residuals and
        # times are the solvers' own) equals the serial one's, relative to its largest entry.
        with h5py.File(f"{tmp}/s-{stem}.h5") as fs, h5py.File(f"{tmp}/p-{stem}.h5") as fp:
            names = []
            fs.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) and n != "history" else None)
            check(len(names) > 20, f"{name}: only {len(names)} datasets in the serial results file")
            for ds in names:
                if ds not in fp:
                    check(False, f"{name}: /{ds} missing from the 2-rank results file")
                    continue
                a, b = np.asarray(fs[ds][()]), np.asarray(fp[ds][()])
                fields = a.dtype.names or [None]
                same = a.shape == b.shape
                for f in fields:
                    x, y = (a[f], b[f]) if f else (a, b)
                    if not same or x.dtype.kind in "OSU":
                        same = same and np.array_equal(x, y)
                        continue
                    x, y = np.asarray(x, float), np.asarray(y, float)
                    same = same and (x.size == 0 or np.abs(x - y).max() <= 1e-9 * max(1.0, np.abs(x).max()))
                check(same, f"{name}: /{ds} differs between the serial and the 2-rank results file")
                # Same storage too: the ranks' rows go into chunked, compressed datasets.
                check((fs[ds].chunks is None) == (fp[ds].chunks is None) and fs[ds].compression == fp[ds].compression,
                      f"{name}: /{ds} stored as {fp[ds].compression} on 2 ranks, {fs[ds].compression} serially")

    # Without --output rank 0 writes no results file and tells the other ranks, which wait to
    # write their rows of its fields, that there is none: the run ends on every rank.
    try:
        rc, out, err = run([os.path.join(meshes, "cow.off"), "--solver", "pdap", "--backend", "petsc", "--json", "-q"],
                           ranks=2, timeout=120)
        check(rc == 0 and json.loads(out)["files"] == [], f"no --output on 2 ranks: exit status {rc}: {err[-300:]}")
    except subprocess.TimeoutExpired:
        check(False, "no --output on 2 ranks: mpirun -n 2 hung")

    # --no-msh: rank 0 gathers no field (there are no Gmsh views), the ranks still write theirs.
    rc, out, err = run([os.path.join(meshes, "cow.off"), "--solver", "pdap", "--backend", "petsc", "--json", "-q",
                        "--no-msh", "--no-pictures", "--output", f"{tmp}/nm/cow"], ranks=2)
    check(rc == 0, f"--no-msh on 2 ranks: exit status {rc}: {err[-300:]}")
    if rc == 0:
        check(sorted(os.listdir(f"{tmp}/nm")) == ["cow.cones.txt", "cow.h5", "cow.xdmf"], f"--no-msh wrote {os.listdir(tmp + '/nm')}")
        with h5py.File(f"{tmp}/s-cow.h5") as fs, h5py.File(f"{tmp}/nm/cow.h5") as fp:
            for name in fs["fields"]:
                x, y = fs["fields"][name][()], fp["fields"][name][()]
                check(x.shape == y.shape and np.abs(x - y).max() <= 1e-9 * max(1.0, np.abs(x).max()),
                      f"--no-msh on 2 ranks: /fields/{name} differs from the serial run's")

    # Outside the distributed path's scope: one note, the replicated run, the serial optimum.
    two = os.path.join(tmp, "two-tetrahedra.off")
    with open(two, "w") as f:
        f.write("OFF\n8 8 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 0\n4 0 0\n3 1 0\n3 0 1\n")
        for base in (0, 4):
            for t in ((0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)):
                f.write("3 %d %d %d\n" % tuple(base + v for v in t))
    for what, args, why in [("--free-cones", [os.path.join(meshes, "cow.off"), "--free-cones", "0"], "free cones are not distributed"),
                            ("two components", [two], "several connected components")]:
        rc_s, out_s, _ = run(args + ["--solver", "pdap", "--json", "--no-flatten"])
        rc_p, out_p, err_p = run(args + ["--solver", "pdap", "--backend", "petsc", "--json", "--no-flatten"], ranks=2)
        check(rc_s == 0 and rc_p == 0, f"{what}: exit statuses {rc_s} (serial), {rc_p} (2 ranks): {err_p[-300:]}")
        if rc_s or rc_p:
            continue
        notes = [l for l in err_p.splitlines() if l.startswith("madcones: note: not distributed")]
        check(len(notes) == 1 and why in notes[0], f"{what}: want one 'not distributed ({why})' note, got {notes}")
        s, p = json.loads(out_s), json.loads(out_p)
        check(abs(s["objective"] - p["objective"]) <= 1e-9 * abs(s["objective"]), f"{what}: objectives {s['objective']}, {p['objective']}")

    # madcones-flatten (single-process) under mpirun: one JSON document, its file written once.
    flatten = os.path.join(os.path.dirname(madcones), "madcones-flatten")
    cmd = [mpiexec, "-n", "2", "--oversubscribe", flatten, os.path.join(meshes, "cow.off"), f"{tmp}/s-cow.cones.txt",
           "--json", "--no-pictures", "--output", f"{tmp}/f/cow"]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=240)
    check(p.returncode == 0, f"madcones-flatten under mpirun -n 2: exit status {p.returncode}: {p.stderr[-300:]}")
    if p.returncode == 0:
        check(json.loads(p.stdout)["uv_valid"] is True, "madcones-flatten under mpirun -n 2: cow's layout not valid")
        check(os.listdir(f"{tmp}/f") == ["cow.uv.obj"], f"madcones-flatten under mpirun -n 2 wrote {os.listdir(tmp + '/f')}")

    # Bad input under MPI: non-zero on every rank (mpirun's status), one error line, no files.
    bad = os.path.join(tmp, "truncated.off")
    with open(bad, "w") as f:
        f.write("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    for what, args in [("a missing file", [os.path.join(tmp, "absent.off")]),
                       ("a truncated file", [bad]),
                       ("a bad option", [os.path.join(meshes, "cow.off"), "--lambda", "-1"]),
                       ("an infeasible problem", [os.path.join(meshes, "cow.off"), "--no-cones"])]:
        out_dir = os.path.join(tmp, "bad-" + what.replace(" ", "-"))
        try:
            rc, out, err = run(args + ["--solver", "pdap", "--backend", "petsc", "--output", f"{out_dir}/x"], ranks=2,
                               timeout=120)
        except subprocess.TimeoutExpired:
            check(False, f"{what}: mpirun -n 2 hung")
            continue
        check(rc != 0, f"{what}: exit status 0 under mpirun -n 2")
        errs = [l for l in err.splitlines() if l.startswith("madcones: error")]
        check(len(errs) == 1, f"{what}: {len(errs)} error lines under mpirun -n 2 (want 1): {errs}")
        check(not os.path.exists(out_dir) or not os.listdir(out_dir), f"{what}: files written under mpirun -n 2")

print("mpi_two_ranks:", "ok" if not errors else f"{len(errors)} failures")
sys.exit(1 if errors else 0)
