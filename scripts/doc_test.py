#!/usr/bin/env python3
"""Runs the shell blocks of the project's Markdown documents and checks the figures they quote.

spec/docs.md has the rules (DOC-1 …). In short, for each document:

* every ```sh block runs, in order, in one bash session (`set -e`) inside a fresh temporary
  folder, with `sm` and `build/cli/scenemark` the built binary (and `build/app/scenemark-app`
  the app when it is built);
* a ```output block right after a ```sh block quotes what that block prints (stdout and stderr):
  each of its lines must appear, in order, among the printed lines; `…` stands for any text
  within a line (ids, timings), and a line that is only `…` just marks an omission;
* a picture `![…](images/NAME.png)` after a block must be made by that block (a file NAME.png in
  the folder it ran in) at the size of the committed picture;
* a block whose first line is `# not run by the doc test: WHY` is not run; each of its
  scenemark commands is run in an empty folder and must not be a usage error (exit 2), so a
  misspelt verb or flag still fails;
* a block whose first line is `# run by the doc test only with --images: WHY` is treated the
  same way, except with --images, when it runs;
* `<!-- doc test setup: … -->` before a block holds commands run first (data the block needs
  that the reader brings, e.g. a ScanNet folder made from the generated room).

Updating after an algorithm change is one command:
    scripts/doc_test.py --update            # rewrite every quoted figure that changed, in place
    scripts/doc_test.py --update --images   # … and remake the pictures (scripts/docs-images.sh)
A quoted line whose words changed (not only its figures) is not rewritten: it is reported, to be
edited by hand.
"""

import argparse
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_DOCUMENTS = ["docs/walkthrough.md", "README.md"]
NOT_RUN = re.compile(r"^#\s*not run by the doc test:\s*(.+)$")
IMAGES_ONLY = re.compile(r"^#\s*run by the doc test only with --images:\s*(.+)$")
SETUP = re.compile(r"^<!--\s*doc test setup:.*$")  # the rest of the line says what it makes
IMAGE = re.compile(r"!\[[^\]]*\]\((?:docs/)?images/([^)\s]+\.png)\)")
# A figure: an integer or decimal, not part of a word (frame4, scene0000_00 and hex ids are words).
NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?![\w])")
ELLIPSIS = "…"
SCENEMARK_COMMAND = re.compile(r"^\s*(sm|build/cli/scenemark)\s")


class Block:
    def __init__(self, kind, start, lines):
        self.kind = kind  # "sh" or "output"
        self.start = start  # line number (1-based) of the first line inside the fence
        self.lines = lines
        self.output = None  # the output block quoting this sh block
        self.setup = []
        self.images = []  # (line number, name)
        self.mode = "run"  # run | parse | images
        self.reason = ""


def parse(path):
    """The sh blocks of a Markdown file, each with its output block, setup and pictures."""
    with open(path, encoding="utf-8") as f:
        text = f.read().split("\n")
    blocks, pending_setup = [], []
    i = 0
    last_sh = None
    while i < len(text):
        line = text[i]
        fence = re.match(r"^```(\w*)\s*$", line)
        if SETUP.match(line.strip()):
            j = i + 1
            while j < len(text) and text[j].strip() != "-->":
                pending_setup.append(text[j])
                j += 1
            i = j + 1
            continue
        if fence and fence.group(1) in ("sh", "output"):
            j = i + 1
            while j < len(text) and not text[j].startswith("```"):
                j += 1
            block = Block(fence.group(1), i + 2, text[i + 1 : j])
            if block.kind == "sh":
                block.setup, pending_setup = pending_setup, []
                first = block.lines[0] if block.lines else ""
                if NOT_RUN.match(first):
                    block.mode, block.reason = "parse", NOT_RUN.match(first).group(1)
                elif IMAGES_ONLY.match(first):
                    block.mode, block.reason = "images", IMAGES_ONLY.match(first).group(1)
                blocks.append(block)
                last_sh = block
            elif last_sh is not None and last_sh.output is None and not any(
                IMAGE.search(t) for t in text[last_sh.start + len(last_sh.lines) : i]
            ):
                last_sh.output = block
            i = j + 1
            continue
        if last_sh is not None:
            for m in IMAGE.finditer(line):
                last_sh.images.append((i + 1, m.group(1)))
        i += 1
    return text, blocks


def normalise(line):
    return " ".join(line.split())


def line_patterns(expected):
    """(exact, shape) regexes for a quoted line: shape lets every figure differ."""
    exact, shape = [], []
    for k, piece in enumerate(normalise(expected).split(ELLIPSIS)):
        if k:
            exact.append(".*")
            shape.append(".*")
        at = 0
        for m in NUMBER.finditer(piece):
            literal = re.escape(piece[at : m.start()])
            exact.append(literal + re.escape(m.group(0)))
            shape.append(literal + "(" + NUMBER.pattern + ")")
            at = m.end()
        exact.append(re.escape(piece[at:]))
        shape.append(re.escape(piece[at:]))
    return re.compile("".join(exact)), re.compile("".join(shape))


def with_figures(expected, figures):
    """The quoted line with its figures replaced, in order, by `figures` (its spacing kept)."""
    out, k = [], 0
    for piece in expected.split(ELLIPSIS):
        def swap(m):
            nonlocal k
            k += 1
            return figures[k - 1]
        out.append(NUMBER.sub(swap, piece))
    return ELLIPSIS.join(out)


def compare(block, printed):
    """Mismatches of an output block against the printed lines: (md line, quoted, printed, new quote or None)."""
    actual = [normalise(l) for l in printed if l.strip()]
    problems, at = [], 0
    for offset, expected in enumerate(block.output.lines):
        if not expected.strip() or expected.strip() == ELLIPSIS:
            continue
        exact, shape = line_patterns(expected)
        md_line = block.output.start + offset
        hit = next((k for k in range(at, len(actual)) if exact.fullmatch(actual[k])), None)
        if hit is not None:
            at = hit + 1
            continue
        near = next((k for k in range(at, len(actual)) if shape.fullmatch(actual[k])), None)
        if near is not None:
            figures = list(shape.fullmatch(actual[near]).groups())
            problems.append((md_line, expected, actual[near], with_figures(expected, figures)))
            at = near + 1
        else:
            problems.append((md_line, expected, None, None))
    return problems


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    return struct.unpack(">II", head[16:24])


def session_script(blocks, run_images):
    """One bash script running every block, each between markers on stdout."""
    s = ["set -e", 'sm() { "$SM_BINARY" "$@"; }', "exec 2>&1"]
    for n, b in enumerate(blocks):
        s.append("printf '\\n@@doc-test begin %d@@\\n'" % n)
        s.extend(b.setup)
        if b.mode == "run" or (b.mode == "images" and run_images):
            s.extend(b.lines)
        else:
            s.extend(parse_check(b))
        s.append("printf '\\n@@doc-test end %d@@\\n'" % n)
    return "\n".join(s) + "\n"


def parse_check(block):
    """Each scenemark command of a block that is not run, in an empty folder: anything but a usage error."""
    out, joined = [], ""
    for line in block.lines:
        joined += line.rstrip("\\") + " " if line.endswith("\\") else line
        if line.endswith("\\"):
            continue
        command, joined = joined, ""
        if not SCENEMARK_COMMAND.match(command):
            continue
        quoted = command.replace("'", "'\\''")
        out.append(
            "rc=0; ( cd \"$(mktemp -d -p \"$DOC_TEST_WORK\")\" && eval '%s' ) >\"$DOC_TEST_WORK/parse.log\" 2>&1 || rc=$?; "
            "if [ $rc -eq 2 ]; then echo 'doc test: usage error (exit 2) from: %s'; cat \"$DOC_TEST_WORK/parse.log\"; exit 2; fi"
            % (quoted, quoted)
        )
    return out


def made_picture(work, name):
    """DOC-4: NAME.png in the folder the blocks ran in, else the one file of that name below it."""
    top = os.path.join(work, name)
    if os.path.exists(top):
        return top
    found = sorted(os.path.join(d, name) for d, _, files in os.walk(work) if name in files)
    return found[0] if len(found) == 1 else top


def link_build(work, binary, app):
    os.makedirs(os.path.join(work, "build", "cli"))
    os.symlink(binary, os.path.join(work, "build", "cli", "scenemark"))
    if app:
        os.makedirs(os.path.join(work, "build", "app"))
        os.symlink(app, os.path.join(work, "build", "app", "scenemark-app"))


def run_document(path, args):
    text, blocks = parse(path)
    name = os.path.relpath(path, ROOT)
    work = tempfile.mkdtemp(prefix="doc-test-")
    try:
        link_build(work, args.binary, args.app)
        env = dict(os.environ, SM_BINARY=args.binary, HOME=work, DOC_TEST_WORK=work, SCENEMARK_AUTHOR=os.environ.get("SCENEMARK_AUTHOR", ""))
        if not env["SCENEMARK_AUTHOR"]:
            del env["SCENEMARK_AUTHOR"]
        start = time.monotonic()
        proc = subprocess.run(["bash", "-c", session_script(blocks, args.images)], cwd=work, env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        seconds = time.monotonic() - start
        with open(os.path.join(work, "doc-test.log"), "wb") as log:  # what every block printed, for --keep
            log.write(proc.stdout)
        printed, current, ended = {}, None, set()
        for line in proc.stdout.decode("utf-8", "replace").split("\n"):
            m = re.match(r"^@@doc-test (begin|end) (\d+)@@$", line)
            if m:
                current = int(m.group(2)) if m.group(1) == "begin" else None
                printed.setdefault(int(m.group(2)), [])
                if m.group(1) == "end":
                    ended.add(int(m.group(2)))
                continue
            if current is not None:
                printed.setdefault(current, []).append(line)
        failures, updates = [], {}
        for n, b in enumerate(blocks):
            where = "%s:%d" % (name, b.start)
            if n not in ended:  # the first block that did not end is the one that failed; later ones never ran
                tail = "\n".join("    | " + l for l in printed.get(n, [])[-25:])
                failures.append("%s: the block failed (exit %d); it printed:\n%s" % (where, proc.returncode, tail))
                break
            ran = b.mode == "run" or (b.mode == "images" and args.images)
            if not ran:
                print("%s: not run (%s); its scenemark commands parse" % (where, b.reason))
                continue
            if b.output:
                for md_line, quoted, actual, new in compare(b, printed.get(n, [])):
                    if new is not None:
                        updates[md_line] = new
                        failures.append("%s:%d: figures differ\n    quoted:  %s\n    printed: %s" % (name, md_line, quoted.strip(), actual))
                    else:
                        out = "\n".join("    | " + l for l in printed.get(n, []) if l.strip())
                        failures.append("%s:%d: no printed line like\n    %s\n  the block printed:\n%s" % (name, md_line, quoted.strip(), out))
            for md_line, image in b.images:
                made = made_picture(work, image)
                committed = os.path.join(ROOT, "docs", "images", image)
                if not os.path.exists(made):
                    failures.append("%s:%d: the picture %s is not made by the block before it (no %s)" % (name, md_line, image, image))
                elif args.images:
                    shutil.copyfile(made, committed)
                elif os.path.exists(committed) and png_size(made) != png_size(committed):
                    failures.append("%s:%d: %s is %s in docs/images but the block makes %s (remake: scripts/docs-images.sh)"
                                    % (name, md_line, image, "x".join(map(str, png_size(committed))), "x".join(map(str, png_size(made)))))
        figure_only = [f for f in failures if "figures differ" in f]
        if args.update and updates:
            for md_line, new in updates.items():
                text[md_line - 1] = new
            with open(path, "w", encoding="utf-8") as f:
                f.write("\n".join(text))
            print("%s: rewrote %d quoted line(s) with the figures printed now" % (name, len(updates)))
            failures = [f for f in failures if f not in figure_only]
        for f in failures:
            print(f)
        print("%s: %d blocks in %.1f s, %s" % (name, len(blocks), seconds, "ok" if not failures else "%d problem(s)" % len(failures)))
        if args.keep:
            print("%s: ran in %s (kept)" % (name, work))
        return not failures
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("documents", nargs="*", help="Markdown files (default: %s)" % ", ".join(DEFAULT_DOCUMENTS))
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "cli", "scenemark"), help="the scenemark binary")
    parser.add_argument("--app", default=os.path.join(ROOT, "build", "app", "scenemark-app"), help="the app binary, if built")
    parser.add_argument("--update", action="store_true", help="rewrite the quoted figures that changed, in place")
    parser.add_argument("--images", action="store_true", help="also run the --images blocks and copy the pictures into docs/images")
    parser.add_argument("--keep", action="store_true", help="keep the temporary folders (their paths are printed)")
    args = parser.parse_args()
    args.binary = os.path.abspath(args.binary)
    args.app = os.path.abspath(args.app) if os.path.exists(args.app) else None
    if not os.access(args.binary, os.X_OK):
        sys.exit("doc test: no scenemark binary at %s (build first, or pass --binary)" % args.binary)
    documents = args.documents or [os.path.join(ROOT, d) for d in DEFAULT_DOCUMENTS]
    ok = all([run_document(os.path.abspath(d), args) for d in documents])
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
