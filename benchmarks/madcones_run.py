"""One `madcones ... --json -q` run for the benchmark scripts: the parsed JSON document, or
None and the reason (the last stderr line, or the timeout)."""
import glob
import json
import os
import subprocess


def run_json(madcones, mesh, args, timeout, ok_codes=(0,)):
    cmd = [madcones, mesh, "--json", "-q"] + list(args)
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, "timeout %g s" % timeout
    if p.returncode not in ok_codes:
        return None, (p.stderr.strip().splitlines() or ["exit %d" % p.returncode])[-1]
    return json.loads(p.stdout), None


def mesh_files(directory):
    """The meshes madcones reads, sorted by name."""
    return sorted(m for ext in ("off", "obj", "ply", "stl") for m in glob.glob(os.path.join(directory, "*." + ext)))
