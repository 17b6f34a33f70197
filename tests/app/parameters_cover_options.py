#!/usr/bin/python3
"""Every option `madcones --help` lists is recorded in the results file's /parameters (under
its own name, or the name the table below gives), every default --help shows is the value
/parameters records for a run with defaults, and the JSON's "parameters" object holds the same
names and values as /parameters. All three come from one table (apps/madcones/option_table.cpp);
this catches an option declared outside it and not recorded, and defaults that drift apart.
    parameters_cover_options.py APPS_DIR MESHES_DIR"""
import os
import re
import subprocess
import sys
import tempfile

import h5py
import json
import math

# Options that are not parameters of the computation, and options recorded under another name.
NOT_PARAMETERS = {"--help", "--version", "--output", "--json", "--quiet"}
RECORDED_AS = {
    "--max-rms-u": "budget_max_rms_u", "--cones": "budget_max_cones",
    "--cone-weight": "cone_weight_file", "--distortion-weight": "distortion_weight_file",
    "--no-cone-mask": "no_cone_mask_file", "--no-distortion-mask": "no_distortion_mask_file",
    "--angle-bounds": "angle_lower", "--positive-cones": "angle_lower", "--no-cones": "allow_cones",
    "--no-reoptimize": "reoptimize", "--one-based": "one_based_output", "--no-pictures": "pictures", "--no-flatten": "flatten",
    "--no-msh": "msh",
    "--variant": "variant_requested",
}


def main(apps, meshes):
    madcones = os.path.join(apps, "madcones")
    help_text = subprocess.run([madcones, "--help"], capture_output=True, text=True, check=True).stdout
    options = {}  # option → default shown by --help (None: none shown)
    for line in help_text.splitlines():
        m = re.match(r"\s+(?:-\w,)?(--[a-z0-9-]+)(\s+\S+)?", line)
        if not m:
            continue
        default = re.search(r"=(\S+)", m.group(2) or "")
        options[m.group(1)] = default.group(1) if default else None
    errors = []
    with tempfile.TemporaryDirectory() as d:
        prefix = os.path.join(d, "m")
        out = subprocess.run([madcones, os.path.join(meshes, "mushroom.off"), "-q", "--no-pictures", "--json", "--output",
                              prefix], check=True, capture_output=True, text=True).stdout
        recorded = dict(h5py.File(prefix + ".h5", "r")["/parameters"].attrs)
    in_json = json.loads(out)["parameters"]
    if sorted(in_json) != sorted(recorded):
        errors.append("JSON parameters %s differ from /parameters %s" % (sorted(set(in_json) ^ set(recorded)), ""))
    for name, value in recorded.items():
        value = value.decode() if isinstance(value, bytes) else value
        j = in_json.get(name)
        if isinstance(value, str):
            same = j == value
        elif j is None:
            same = not math.isfinite(float(value))  # JSON has no inf/nan: written as null
        else:
            same = abs(float(j) - float(value)) <= 1e-12 * max(1.0, abs(float(value)))
        if not same:
            errors.append("parameter %s: /parameters %r, JSON %r" % (name, value, j))
    for opt, default in sorted(options.items()):
        if opt in NOT_PARAMETERS:
            continue
        name = RECORDED_AS.get(opt, opt[2:].replace("-", "_"))
        if name not in recorded:
            errors.append("%s: not in /parameters (as %s)" % (opt, name))
            continue
        if default is None or opt in RECORDED_AS:
            continue
        value = recorded[name]
        value = value.decode() if isinstance(value, bytes) else value
        try:
            same = abs(float(default) - float(value)) <= 1e-12 * max(1.0, abs(float(default)))
        except ValueError:
            same = str(default) == str(value) or name == "variant_requested"
        if not same:
            errors.append("%s: --help shows default %s, /parameters records %s" % (opt, default, value))
    print("%d options checked against /parameters" % len(options))
    for e in errors:
        print("FAIL " + e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
