#!/usr/bin/python3
"""Runs the shell commands the documentation shows, so that the docs cannot drift.

    doc_commands.py APPS_DIR MESHES_DIR [SOURCE_DIR] [--timeout S] [--jobs N] [--list] [--run-slow]

Commands are taken from README.md, doc/*.md and doc/tutorials/*.md (indented 4-space code
lines and lines inside ``` fences; a `$ ` prompt and any path prefix of the program such as
`build/apps/` are allowed, a trailing backslash continues the command on the next line) and
from the "Examples:" footers of the --help output of madcones, madcones-inspect,
madcones-flatten, madcones-study and each madcones-study subcommand.

A command is run when it
  * names a libcgal-demo mesh (a file name that exists in MESHES_DIR, bare or with any path
    prefix: the token is replaced by the mesh's full path), or
  * consumes the output of such a command earlier in the same code block (a token that starts
    with that command's --output PREFIX, e.g. `madcones-inspect out/lion.h5` after
    `madcones lion-head.off ... --output out/lion`), or
  * needs no input file at all: madcones-study with a concrete `--geometry NAME`.
Every code block (and every --help footer) runs in a fresh temporary directory, in order, so
later lines see the files of earlier ones. The program is resolved to APPS_DIR. Expected exit
status 0, or N where the doc's comment on the line says so (`# exit status N`, `# exits N`).

A `printf '…' > FILE` or `echo … > FILE` line with a relative FILE writes an input for the
lines after it: it runs as shown, and FILE counts as an earlier output.

Not run, with a line saying why: commands with placeholders (MESH, FILE, G, …) instead of a
file. FAIL without being run: a command naming a mesh file (.obj .off .ply .stl .msh) that is
neither in libcgal-demo nor written earlier in its block (a reader cannot run it as shown), and
a program with a path prefix other than `build/apps/` (the build directory scripts/setup.sh
makes; docs run from the repository root). Commands known to take longer than the timeout are
listed in KNOWN_SLOW and reported as skipped (--run-slow runs them); any other command that
times out fails.

Prints one line per command (ok / FAIL with the last stderr line / skip and why) and exits 1
if any command failed.
"""
import argparse
import os
import re
import shlex
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

PROGRAMS = ("madcones", "madcones-inspect", "madcones-render", "madcones-render-uv", "madcones-flatten", "madcones-study",
            "madcones-study-plot")
# A command line: optional `$ ` prompt, optional path prefix, one of the programs, then a blank or the end.
# A line that writes a small input file for the commands after it (`printf '…' > out/x.txt`):
# run as shown, in the block's directory; the file counts as an earlier output.
SETUP_RE = re.compile(r"^(?:\$\s+)?(?:printf|echo)\s.*>\s*([A-Za-z0-9_.][^\s/]*(?:/[^\s/]+)*)\s*$")
COMMAND_RE = re.compile(
    r"^(?:\$\s+)?([^\s$#]*/)?(madcones(?:-inspect|-render-uv|-render|-flatten|-study-plot|-study)?)(?=\s|$)")
# The only path prefix a doc may put before a program: the build directory scripts/setup.sh makes.
BUILD_PREFIXES = ("", "build/apps/")
MESH_EXTENSIONS = (".obj", ".off", ".ply", ".stl", ".msh")
OPERATORS = {"&&", "||", ";", "|", "(", ")", ">", ">>", "<", "&", "2>", "2>&1"}
EXPECTED_STATUS_RE = re.compile(r"#.*?\bexit(?:s)?(?:\s+(?:status|code))?(?:\s+with)?\s+(\d+)", re.IGNORECASE)
# Help footers whose examples are run, as argument lists of the program; then every subcommand
# that `madcones-study --help` lists under "Subcommands:".
FOOTERS = [["madcones"], ["madcones-inspect"], ["madcones-flatten"], ["madcones-study"]]

# Commands that are known to take longer than the timeout (60 s): skipped and reported unless
# --run-slow. Only a command measured to exceed 60 s on this project's 2-core machine belongs
# here; everything shown in a doc should rather be made fast. Key: the command as shown
# (normalised whitespace) -> why.
KNOWN_SLOW = {
}


class Command:
    def __init__(self, where, block, text, expected=0):
        self.where = where          # "doc/cli.md:12" or "madcones --help"
        self.block = block          # key of the code block (one temporary directory each)
        self.text = text            # the command as shown, prompt removed
        self.expected = expected
        self.argv = None            # the shell line to run, or None
        self.skip = None            # why it is not run
        self.fail = None            # why it fails without being run
        self.slow = False           # in KNOWN_SLOW: run only with --run-slow, then without a timeout


def code_blocks(path):
    """Yields (first line number, [(line number, text)]) for each fenced or indented code block."""
    lines = open(path, encoding="utf-8").read().split("\n")
    i, n = 0, len(lines)
    while i < n:
        line = lines[i]
        fence = re.match(r"^\s*(```+|~~~+)", line)
        if fence:
            marker = fence.group(1)
            body, j = [], i + 1
            while j < n and not lines[j].strip().startswith(marker):
                body.append((j + 1, lines[j]))
                j += 1
            yield i + 1, body
            i = j + 1
            continue
        if line.startswith("    ") and line.strip():
            body, j = [], i
            while j < n and (lines[j].startswith("    ") or not lines[j].strip()) \
                    and not re.match(r"^\s*(```|~~~)", lines[j]):
                body.append((j + 1, lines[j]))
                j += 1
            while body and not body[-1][1].strip():
                body.pop()
            yield i + 1, body
            i = j
            continue
        i += 1


def commands_of_block(body, prompt_only=None):
    """The command lines of a block: [(line number, command text)], continuations joined."""
    stripped = [(k, t.strip()) for k, t in body]
    if prompt_only is None:
        prompt_only = any(t.startswith("$ ") for _, t in stripped)
    out, k = [], 0
    while k < len(stripped):
        number, text = stripped[k]
        k += 1
        if prompt_only and not text.startswith("$ "):
            continue
        if not COMMAND_RE.match(text) and not SETUP_RE.match(text):
            continue
        while text.endswith("\\") and k < len(stripped):
            text = text[:-1].rstrip() + " " + stripped[k][1]
            k += 1
        if text.startswith("$ "):
            text = text[2:].strip()
        out.append((number, text))
    return out


def doc_commands(source_dir):
    files = ["README.md"]
    for sub in ("doc", os.path.join("doc", "tutorials")):
        d = os.path.join(source_dir, sub)
        files += sorted(os.path.join(sub, f) for f in os.listdir(d) if f.endswith(".md"))
    commands, per_file = [], {}
    for rel in files:
        per_file[rel] = 0
        for first, body in code_blocks(os.path.join(source_dir, rel)):
            for number, text in commands_of_block(body):
                expected = EXPECTED_STATUS_RE.search(text)
                commands.append(Command(f"{rel}:{number}", f"{rel}:{first}", text,
                                        int(expected.group(1)) if expected else 0))
                per_file[rel] += 1
    return commands, per_file


def footer_commands(apps_dir):
    commands, per_footer, problems = [], {}, []
    footers = list(FOOTERS)
    k = 0
    while k < len(footers):
        argv = footers[k]
        k += 1
        name = " ".join(argv) + " --help"
        try:
            p = subprocess.run([os.path.join(apps_dir, argv[0])] + argv[1:] + ["--help"],
                               capture_output=True, text=True, timeout=30)
        except (OSError, subprocess.TimeoutExpired) as e:
            problems.append(f"FAIL  {name}: {e}")
            continue
        if p.returncode != 0:
            problems.append(f"FAIL  {name}: exit status {p.returncode}")
            continue
        lines = p.stdout.split("\n")
        if argv == ["madcones-study"]:
            subs = p.stdout.split("\nSubcommands:\n", 1)[1:]
            for sub in re.findall(r"^  ([a-z][a-z0-9-]*)\s", subs[0] if subs else "", re.M):
                footers.append(argv + [sub])
            if not subs:
                problems.append(f"FAIL  {name}: lists no subcommands")
        per_footer[name] = 0
        in_examples = False
        for line in lines:
            if re.match(r"^Examples?:\s*$", line):
                in_examples = True
                continue
            if in_examples:
                if not line.startswith(" ") or not line.strip():
                    in_examples = False
                    continue
                # "  madcones cow.off          what it does": the description follows 2+ blanks.
                text = re.split(r"\s{2,}", line.strip())[0]
                if COMMAND_RE.match(text):
                    commands.append(Command(name, name, text))
                    per_footer[name] += 1
    return commands, per_footer, problems


def tokenize(text):
    lexer = shlex.shlex(text, posix=True, punctuation_chars=True)
    lexer.whitespace_split = True
    lexer.commenters = "#"
    return list(lexer)


def option_value(tokens, names):
    """Values of options `--name V` / `--name=V` (several names: e.g. -o, --output)."""
    values = []
    for k, t in enumerate(tokens):
        for name in names:
            if t == name and k + 1 < len(tokens):
                values.append(tokens[k + 1])
            elif t.startswith(name + "="):
                values.append(t[len(name) + 1:])
    return values


def prepare(commands, apps_dir, meshes_dir):
    """Decides for each command whether it runs and builds the shell line."""
    meshes = set(os.listdir(meshes_dir))
    outputs = {}                         # block -> output prefixes of runnable commands so far
    for c in commands:
        setup = SETUP_RE.match(c.text)
        if setup:
            outputs.setdefault(c.block, []).append(setup.group(1))
            c.argv = c.text[2:] if c.text.startswith("$ ") else c.text
            continue
        try:
            tokens = tokenize(c.text)
        except ValueError as e:
            c.skip = f"cannot be parsed ({e})"
            continue
        prefixes = outputs.setdefault(c.block, [])
        names_mesh = consumes = False
        foreign, wrong_prefix = [], []
        line, program_position = [], True
        for t in tokens:
            if t in OPERATORS:
                line.append(t)
                program_position = True
                continue
            if program_position:
                m = COMMAND_RE.match(t)
                if m and (m.group(1) or "") not in BUILD_PREFIXES:
                    wrong_prefix.append(t)
                line.append(shlex.quote(os.path.join(apps_dir, m.group(2))) if m else shlex.quote(t))
                program_position = False
                continue
            head, value = (t.split("=", 1) if t.startswith("--") and "=" in t else ("", t))
            if os.path.basename(value) in meshes and not value.startswith("-"):
                names_mesh = True
                value = os.path.join(meshes_dir, os.path.basename(value))
            elif any(value.startswith(p) for p in prefixes):
                consumes = True
            elif value.lower().endswith(MESH_EXTENSIONS) and not value.startswith("-"):
                foreign.append(value)
            line.append(shlex.quote(head + "=" + value if head else value))
        geometries = [g for g in option_value(tokens, ("--geometry", "-g")) if re.fullmatch(r"[a-z][a-z0-9-]*", g)]
        geometry = bool(geometries) and os.path.basename(tokens[0]) == "madcones-study"
        if wrong_prefix:
            c.fail = ("runs " + ", ".join(wrong_prefix) + ": a build directory that scripts/setup.sh does not make"
                      " (write build/apps/PROGRAM or the bare PROGRAM)")
            continue
        if foreign:
            c.fail = "names a mesh that is not in libcgal-demo: " + ", ".join(foreign)
            continue
        if not (names_mesh or consumes or geometry):
            c.skip = "no libcgal-demo mesh, geometry or earlier output (placeholder)"
            continue
        prefixes += option_value(tokens, ("--output", "-o"))
        c.argv = " ".join(line)
        key = " ".join(c.text.split())
        if key in KNOWN_SLOW:
            c.skip = "known to take > 60 s: " + KNOWN_SLOW[key]
            c.slow = True


def run_block(cmds, timeout, run_slow):
    """Runs the commands of one block in order in a fresh directory; returns report lines."""
    report = []
    with tempfile.TemporaryDirectory(prefix="madcones-doc-") as tmp:
        for c in cmds:
            if c.fail:
                report.append((False, f"FAIL  {c.where}: {c.text}\n        {c.fail}"))
                continue
            if c.skip and not (run_slow and c.slow):
                report.append((True, f"skip  {c.where}: {c.text}\n        {c.skip}"))
                continue
            start = time.monotonic()
            p = subprocess.Popen(["bash", "-o", "pipefail", "-c", c.argv], cwd=tmp, text=True,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
            try:
                _, err = p.communicate(timeout=None if c.slow else timeout)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.communicate()
                report.append((False, f"FAIL  {c.where}: {c.text}\n        timed out after {timeout:g} s"))
                continue
            seconds = time.monotonic() - start
            if p.returncode == c.expected:
                report.append((True, f"ok    {c.where}: {c.text}  ({seconds:.1f} s)"))
            else:
                last = [l for l in err.strip().split("\n") if l.strip()]
                report.append((False, f"FAIL  {c.where}: {c.text}  ({seconds:.1f} s)\n"
                                      f"        exit status {p.returncode} (expected {c.expected}): "
                                      f"{last[-1] if last else '(no stderr)'}"))
    return report


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("apps_dir")
    ap.add_argument("meshes_dir")
    ap.add_argument("source_dir", nargs="?", default=os.path.normpath(os.path.join(here, "..", "..")))
    ap.add_argument("--timeout", type=float, default=60, help="seconds per command (60)")
    ap.add_argument("--jobs", type=int, default=1, help="code blocks run in parallel (1)")
    ap.add_argument("--list", action="store_true", help="only list the commands found")
    ap.add_argument("--run-slow", action="store_true", help="also run the commands known to be slow")
    args = ap.parse_args()
    apps_dir, meshes_dir = os.path.abspath(args.apps_dir), os.path.abspath(args.meshes_dir)
    if not os.path.isdir(meshes_dir) or not os.path.exists(os.path.join(meshes_dir, "cow.off")):
        print(f"doc_commands: no libcgal-demo meshes in '{meshes_dir}'", file=sys.stderr)
        return 2

    docs, per_file = doc_commands(args.source_dir)
    footers, per_footer, problems = footer_commands(apps_dir)
    commands = docs + footers
    prepare(commands, apps_dir, meshes_dir)
    for name, count in list(per_file.items()) + list(per_footer.items()):
        if count:
            print(f"found {count:3d} command(s) in {name}")
    print(f"found {len(commands)} commands, {sum(c.argv is not None and not c.skip for c in commands)} to run")
    if args.list:
        for c in commands:
            state = "fail" if c.fail else "skip" if c.skip else "run "
            print(f"{state}  {c.where}: {c.text}")
        return 0

    blocks = {}
    for c in commands:
        blocks.setdefault(c.block, []).append(c)
    start = time.monotonic()
    failed = len(problems)
    for line in problems:
        print(line, flush=True)
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for report in pool.map(lambda cmds: run_block(cmds, args.timeout, args.run_slow), blocks.values()):
            for good, line in report:
                failed += not good
                print(line, flush=True)
    print(f"{failed} failed, {time.monotonic() - start:.1f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
