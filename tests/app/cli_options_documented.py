#!/usr/bin/python3
"""Checks that every long option of the command-line apps is documented.

    cli_options_documented.py APPS_DIR [MESHES_DIR] [SOURCE_DIR]

Parses the --help output of madcones, madcones-inspect, madcones-render, madcones-flatten,
madcones-render-uv, madcones-study, each
madcones-study subcommand (listed under "Subcommands:") and madcones-study-plot, collects every
long option (`--name`) and checks that it appears in doc/cli.md (madcones, inspect, render) or
in doc/study.md or doc/cli.md (study and study-plot) as `--name` not followed by more of a
name (so `--cones` is not found in `--cones-png`). --help itself is not checked. MESHES_DIR is
accepted (and ignored) so the same ctest arguments serve both doc tests. Exits 1 listing the
missing options.
"""
import os
import re
import subprocess
import sys

OPTION_RE = re.compile(r"(?<![\w-])--([a-z0-9][a-z0-9-]*)")
IGNORED = {"help"}


def help_text(apps_dir, argv):
    try:
        p = subprocess.run([os.path.join(apps_dir, argv[0])] + argv[1:] + ["--help"],
                           capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired) as e:
        raise RuntimeError(f"{' '.join(argv)} --help: {e}")
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} --help: exit status {p.returncode}: {p.stderr.strip()}")
    return p.stdout


def options_of(text):
    """Long options the help declares: in CLI11's and argparse's option lines, not in prose."""
    names = []
    section = None
    for line in text.split("\n"):
        if re.match(r"^\S.*:\s*$", line):              # "Options:", "options:", "Examples:", …
            section = line.strip().rstrip(":").lower()
            continue
        if section not in ("options", "optional arguments"):
            continue
        # An option line starts (after indentation) with the option itself: "  -l,--lambda …",
        # "  --no-history  …", "  -h, --help  …"; description continuation lines do not.
        m = re.match(r"^\s+((?:-\w,\s?)?--[a-z0-9][a-z0-9-]*)", line)
        if m:
            names += OPTION_RE.findall(m.group(1))
    return names


def subcommands_of(text):
    subs, inside = [], False
    for line in text.split("\n"):
        if re.match(r"^Subcommands:\s*$", line):
            inside = True
            continue
        if inside:
            m = re.match(r"^\s+([a-z][a-z0-9-]*)\s", line)
            if not m:
                break
            subs.append(m.group(1))
    return subs


def documented(docs):
    found = set()
    for path in docs:
        found.update(OPTION_RE.findall(open(path, encoding="utf-8").read()))
    return found


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    apps_dir = sys.argv[1]
    source_dir = sys.argv[3] if len(sys.argv) > 3 else os.path.normpath(
        os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    cli_md = os.path.join(source_dir, "doc", "cli.md")
    study_md = os.path.join(source_dir, "doc", "study.md")
    programs = [(["madcones"], [cli_md]), (["madcones-inspect"], [cli_md]), (["madcones-render"], [cli_md]),
                (["madcones-flatten"], [cli_md]), (["madcones-render-uv"], [cli_md])]
    study = help_text(apps_dir, ["madcones-study"])
    subs = subcommands_of(study)
    if not subs:
        print("cli_options_documented: madcones-study --help lists no subcommands", file=sys.stderr)
        return 1
    programs += [(["madcones-study"], [study_md, cli_md])]
    programs += [(["madcones-study", s], [study_md, cli_md]) for s in subs]
    programs += [(["madcones-study-plot"], [study_md, cli_md])]

    missing, checked = [], 0
    for argv, docs in programs:
        options = [o for o in dict.fromkeys(options_of(help_text(apps_dir, argv))) if o not in IGNORED]
        known = documented(docs)
        absent = [o for o in options if o not in known]
        checked += len(options)
        where = " or ".join(os.path.relpath(d, source_dir) for d in docs)
        print(f"{'ok  ' if not absent else 'FAIL'}  {' '.join(argv)}: {len(options)} long options"
              + (f", not in {where}: " + " ".join("--" + o for o in absent) if absent else ""))
        missing += [(" ".join(argv), o) for o in absent]
    print(f"{checked} options checked, {len(missing)} undocumented")
    return 1 if missing else 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except RuntimeError as e:
        print(f"cli_options_documented: {e}", file=sys.stderr)
        sys.exit(1)
