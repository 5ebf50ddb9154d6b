#!/usr/bin/env python3
"""docs/testing.md, "Docs examples": runs the examples of README.md, docs/*.md and
data/README.md and compares the output they show with what they print, so that the docs cannot
go stale.

    scripts/docs_examples.py [--jaia-aie EXE] [--python PYTHON] [--update] [--list] [PAGE...]

A fenced block is an example when its info string is `sh` (or `bash`, `shell`), `console` or
`python`, or it has none and its first line starts with `$ `. Every example of a page runs in
order in one temporary directory (a copy of data/, a link to scripts/, build/release a link to
EXE's build), with EXE's directory and PYTHON's first on PATH; the page's Python blocks share
one interpreter (PYTHON, where the package is installed), so a block may use what an earlier
one made.

- An `sh` or `python` block must succeed (exit status 0, no exception).
- A `console` block's lines after `$ ` are commands (a line ending in `\\` continues on the
  next); the lines up to the next `$ ` are the output shown: standard output and error as a
  terminal shows them.
- A fence without an info string right after the marker `<!-- docs-example: output -->` is the
  output shown for the example before it.

Shown output is compared line by line, runs of spaces as one; a number matches when the printed
one rounds to it at the digits shown (docs showing 2.34 accept 2.3412); a line `...` stands for
any number of lines. `--update` writes what was printed into the pages where it differs (whole:
a differing output's `...` is replaced too), so the docs' numbers come from this run; the author
reviews the diff.

Markers, HTML comments on the lines before a block, one or more a line (the reader of the page
does not see them):

    <!-- docs-example: skip (REASON) -->   not run; the reason is required (installs packages,
                                            needs ../shared, a user's own file, a long run)
    <!-- docs-example: run: CODE -->       run first, unseen, in the block's language (a shell
                                            command; Python for a python block): a user's file or
                                            variable made from the shipped data; when the block
                                            is skipped, run instead of it (a shorter equivalent)
    <!-- docs-example: fails -->            a console block whose commands may exit non-zero
    <!-- docs-example: output -->           the bare block that follows is the output shown
    <!-- docs-example: output of: COMMAND --> the bare block that follows is the output of
                                            COMMAND, a shell command the page does not show

Exit status 0 when every example ran as shown, 1 otherwise, 2 on a malformed page or marker."""
import argparse
import json
import os
import re
import selectors
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHELL_LANGUAGES = {"sh", "bash", "shell"}
# One block's time limit: the slowest shipped example runs in a few seconds.
BLOCK_TIMEOUT_S = 120
MAX_SHOWN_LINES = 60  # of a differing output, in the report
MARKER = re.compile(r"<!--\s*docs-example:\s*(.*?)\s*-->")
MARKER_LINE = re.compile(r"^\s*(?:<!--\s*docs-example:.*?-->\s*)+$")
FENCE = re.compile(r"^(\s*)(```+)\s*([\w+-]*)\s*$")
# A number: not glued to a word (lake_turns, 00000001.BIN stay text, tokenised the same way on
# both sides).
NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?![\w])")


class PageError(Exception):
    """A malformed page or marker: names the file and line."""


@dataclass
class Expectation:
    """Output shown in a page: lines [first, end) of its file (0-based), with their indent."""

    first: int
    end: int
    indent: str
    lines: list


@dataclass
class Command:
    text: str
    expected: Expectation = None


@dataclass
class Block:
    page: Path
    line: int  # 1-based line of the opening fence
    kind: str  # "sh", "console" or "python"
    code: str = ""
    commands: list = field(default_factory=list)  # console only
    expected: Expectation = None  # a following output block
    skip: str = None
    run: list = field(default_factory=list)
    fails: bool = False

    @property
    def where(self):
        return f"{self.page.relative_to(ROOT) if self.page.is_relative_to(ROOT) else self.page}:{self.line}"


def parse_markers(texts, where):
    markers = {"skip": None, "run": [], "fails": False, "output": False, "output_of": None}
    for text in texts:
        if m := re.fullmatch(r"skip\s*\((.*)\)", text):
            if not m.group(1).strip():
                raise PageError(f"{where}: 'docs-example: skip' needs a reason: skip (REASON)")
            markers["skip"] = m.group(1).strip()
        elif text.startswith("skip"):
            raise PageError(f"{where}: 'docs-example: skip' needs a reason: skip (REASON)")
        elif m := re.fullmatch(r"run:\s*(.+)", text):
            markers["run"].append(m.group(1))
        elif text in ("fails", "output"):
            markers[text] = True
        elif m := re.fullmatch(r"output of:\s*(.+)", text):
            markers["output_of"] = m.group(1)
        else:
            raise PageError(f"{where}: unknown docs-example marker '{text}' (expected 'skip (REASON)', "
                            "'run: CODE', 'fails', 'output' or 'output of: COMMAND')")
    return markers


def console_commands(body, first_line, indent):
    """Splits a console block's lines (body[i] is file line first_line + i) into commands."""
    commands = []
    i = 0
    while i < len(body):
        if not body[i].startswith("$ "):
            raise PageError(f"{first_line + i + 1}: a console block's output must follow a '$ ' command")
        text = body[i][2:]
        while text.endswith("\\") and i + 1 < len(body):
            i += 1
            text = text + "\n" + body[i]
        i += 1
        start = i
        while i < len(body) and not body[i].startswith("$ "):
            i += 1
        command = Command(text)
        command.expected = Expectation(first_line + start, first_line + i, indent, body[start:i])
        commands.append(command)
    return commands


def parse_page(path):
    lines = path.read_text(encoding="utf-8").split("\n")
    rel = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
    blocks = []
    pending = []  # marker texts waiting for their block
    pending_line = 0
    i = 0
    while i < len(lines):
        line = lines[i]
        if MARKER_LINE.match(line):
            if not pending:
                pending_line = i + 1
            pending.extend(m.group(1) for m in MARKER.finditer(line))
            i += 1
            continue
        fence = FENCE.match(line)
        if not fence:
            if line.strip() and pending:
                raise PageError(f"{rel}:{pending_line}: a docs-example marker must come right before a fenced block")
            i += 1
            continue
        indent, ticks, language = fence.groups()
        end = i + 1
        while end < len(lines) and not re.match(rf"^\s*{ticks}\s*$", lines[end]):
            if FENCE.match(lines[end]) and FENCE.match(lines[end]).group(3):
                raise PageError(f"{rel}:{i + 1}: block not closed before the fence at line {end + 1}")
            end += 1
        if end == len(lines):
            raise PageError(f"{rel}:{i + 1}: block not closed")
        body = [b[len(indent):] if b.startswith(indent) else b.lstrip() for b in lines[i + 1:end]]
        markers = parse_markers(pending, f"{rel}:{pending_line}")
        pending = []
        if markers["output"]:
            if language or not blocks or blocks[-1].kind == "console":
                raise PageError(f"{rel}:{i + 1}: an output block is a bare fence after an sh or python example")
            blocks[-1].expected = Expectation(i + 1, end, indent, body)
        elif markers["output_of"]:
            if language:
                raise PageError(f"{rel}:{i + 1}: 'output of:' marks a bare fence (the output shown)")
            blocks.append(Block(path, i + 1, "sh", markers["output_of"], skip=markers["skip"], run=markers["run"],
                                expected=Expectation(i + 1, end, indent, body)))
        else:
            kind = language
            if language in SHELL_LANGUAGES:
                kind = "sh"
            elif not language and body and body[0].startswith("$ "):
                kind = "console"
            if kind in ("sh", "console", "python"):
                block = Block(path, i + 1, kind, "\n".join(body), skip=markers["skip"], run=markers["run"],
                              fails=markers["fails"])
                if kind == "console":
                    try:
                        block.commands = console_commands(body, i + 1, indent)
                    except PageError as e:
                        raise PageError(f"{rel}:{e}") from None
                blocks.append(block)
            elif any(markers.values()):
                raise PageError(f"{rel}:{pending_line}: docs-example marker before a block that is not an example")
        i = end + 1
    if pending:
        raise PageError(f"{rel}:{pending_line}: a docs-example marker at the end of the page")
    return blocks


def tokens(line):
    """A line as text pieces (spaces collapsed) and numbers, alternating."""
    parts = []
    last = 0
    for m in NUMBER.finditer(line):
        parts.append(" ".join(line[last:m.start()].split()))
        parts.append(m.group())
        last = m.end()
    parts.append(" ".join(line[last:].split()))
    return parts


def number_matches(shown, printed):
    mantissa, _, exponent = shown.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    tolerance = 0.5 * 10.0 ** (int(exponent or 0) - decimals)
    # The relative slack only absorbs the binary representation of both numbers.
    return abs(float(printed) - float(shown)) <= tolerance * (1 + 1e-9)


def line_matches(shown, printed):
    a, b = tokens(shown), tokens(printed)
    if len(a) != len(b):
        return False
    for k, (x, y) in enumerate(zip(a, b)):
        if k % 2 == 0:
            if x != y:
                return False
        elif not number_matches(x, y):
            return False
    return True


def output_matches(shown, printed):
    """shown, printed: lists of lines; a shown line '...' matches any number of printed lines."""
    if not shown:
        return not printed
    if shown[0].strip() == "...":
        return any(output_matches(shown[1:], printed[k:]) for k in range(len(printed) + 1))
    return bool(printed) and line_matches(shown[0], printed[0]) and output_matches(shown[1:], printed[1:])


def printed_lines(text):
    lines = [line.rstrip() for line in text.replace("\r\n", "\n").split("\n")]
    while lines and not lines[-1]:
        lines.pop()
    return lines


def shown_lines(lines):
    lines = [line.rstrip() for line in lines]
    while lines and not lines[-1]:
        lines.pop()
    return lines


# The page's Python interpreter: reads one JSON request a line on stdin ({"code", "name"}),
# answers on the descriptor given as argv[1] ({"output", "error"}); the blocks share globals.
WORKER = r"""
import contextlib, io, json, os, sys, traceback
answers = os.fdopen(int(sys.argv[1]), "w")
scope = {"__name__": "__main__"}
for request in sys.stdin:
    request = json.loads(request)
    output = io.StringIO()
    error = None
    try:
        with contextlib.redirect_stdout(output), contextlib.redirect_stderr(output):
            exec(compile(request["code"], request["name"], "exec"), scope)
    except BaseException:
        error = traceback.format_exc()
    answers.write(json.dumps({"output": output.getvalue(), "error": error}) + "\n")
    answers.flush()
"""


class PythonSession:
    def __init__(self, python, cwd, env):
        read_end, write_end = os.pipe()
        self.log = tempfile.TemporaryFile(mode="w+")
        self.process = subprocess.Popen([python, "-c", WORKER, str(write_end)], cwd=cwd, env=env,
                                        stdin=subprocess.PIPE, stdout=self.log, stderr=self.log,
                                        pass_fds=(write_end,), text=True)
        os.close(write_end)
        self.answers = os.fdopen(read_end)

    def run(self, code, name):
        self.process.stdin.write(json.dumps({"code": code, "name": name}) + "\n")
        self.process.stdin.flush()
        selector = selectors.DefaultSelector()
        selector.register(self.answers, selectors.EVENT_READ)
        if not selector.select(BLOCK_TIMEOUT_S):
            self.process.kill()
            return "", f"no answer in {BLOCK_TIMEOUT_S} s"
        answer = self.answers.readline()
        if not answer:
            self.log.seek(0)
            return "", "the Python interpreter ended:\n" + self.log.read()[-2000:]
        answer = json.loads(answer)
        return answer["output"], answer["error"]

    def close(self):
        self.process.stdin.close()
        self.process.wait(timeout=30)
        self.answers.close()
        self.log.close()


def shell(command, cwd, env):
    """Runs a command in bash (-e, pipefail); returns (exit status, stdout and stderr merged)."""
    try:
        done = subprocess.run(["bash", "-c", "set -eo pipefail\n" + command], cwd=cwd, env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              timeout=BLOCK_TIMEOUT_S)
    except subprocess.TimeoutExpired as e:
        return 124, (e.stdout or "") + f"\n(killed after {BLOCK_TIMEOUT_S} s)"
    return done.returncode, done.stdout


class Runner:
    def __init__(self, args):
        self.args = args
        self.failures = 0
        self.passed = 0
        self.skipped = 0
        self.edits = {}  # page -> [(Expectation, printed lines)]
        bin_dirs = [str(Path(args.jaia_aie).resolve().parent), str(Path(args.python).absolute().parent)]
        self.env = dict(os.environ, PATH=os.pathsep.join(bin_dirs + [os.environ.get("PATH", "")]),
                        MPLBACKEND="Agg", LC_ALL="C.UTF-8", JAIA_AIE_CLI=str(Path(args.jaia_aie).resolve()))

    def fail(self, block, what, output=""):
        self.failures += 1
        print(f"FAIL {block.where}: {what}")
        for line in printed_lines(output)[-MAX_SHOWN_LINES:]:
            print(f"    | {line}")

    def compare(self, block, label, expected, output):
        printed = printed_lines(output)
        shown = shown_lines(expected.lines)
        if output_matches(shown, printed):
            return True
        if self.args.update:
            self.edits.setdefault(block.page, []).append((expected, printed))
            print(f"UPDATE {block.where}: {label}")
            return True
        first = next((k for k, (x, y) in enumerate(zip(shown, printed)) if not line_matches(x, y)),
                     min(len(shown), len(printed)))
        self.fail(block, f"{label}: the output differs from the one shown (file lines "
                  f"{expected.first + 1}-{expected.end}) from its line {first + 1}; shown, then printed:")
        for line in shown[:MAX_SHOWN_LINES]:
            print(f"    - {line}")
        for line in printed[:MAX_SHOWN_LINES]:
            print(f"    + {line}")
        return False

    def run_page(self, page, blocks):
        with tempfile.TemporaryDirectory(prefix="docs-example-") as directory:
            shutil.copytree(ROOT / "data", Path(directory) / "data")
            os.symlink(ROOT / "scripts", Path(directory) / "scripts")
            # The docs name the build of scripts/demo.sh and scripts/test.sh: build/release.
            (Path(directory) / "build").mkdir()
            os.symlink(Path(self.args.jaia_aie).resolve().parent.parent, Path(directory) / "build/release")
            session = None
            try:
                for block in blocks:
                    started = time.monotonic()
                    ok = True
                    for code in block.run:
                        if block.kind == "python":
                            if session is None:
                                session = PythonSession(self.args.python, directory, self.env)
                            output, error = session.run(code, f"{block.where} (run:)")
                            status = 1 if error else 0
                            output += error or ""
                        else:
                            status, output = shell(code, directory, self.env)
                        if status != 0:
                            self.fail(block, f"its 'run:' code failed ({status}): {code}", output)
                            ok = False
                    if not ok:
                        continue
                    if block.skip is not None:
                        self.skipped += 1
                        print(f"SKIP {block.where}: {block.skip}")
                        continue
                    if block.kind == "python":
                        if session is None:
                            session = PythonSession(self.args.python, directory, self.env)
                        output, error = session.run(block.code, block.where)
                        if error:
                            ok = False
                            self.fail(block, "the Python block raised", output + error)
                        elif block.expected:
                            ok = self.compare(block, "output", block.expected, output)
                    elif block.kind == "sh":
                        status, output = shell(block.code, directory, self.env)
                        if status != 0:
                            ok = False
                            self.fail(block, f"exit status {status}", output)
                        elif block.expected:
                            ok = self.compare(block, "output", block.expected, output)
                    else:
                        for command in block.commands:
                            status, output = shell(command.text, directory, self.env)
                            if status != 0 and not block.fails:
                                ok = False
                                self.fail(block, f"'{command.text}' exited {status}", output)
                                break
                            if not self.compare(block, f"'{command.text}'", command.expected, output):
                                ok = False
                                break
                    if ok:
                        self.passed += 1
                        print(f"PASS {block.where} ({block.kind}, {time.monotonic() - started:.1f} s)")
            finally:
                if session:
                    session.close()

    def write_updates(self):
        for page, edits in self.edits.items():
            lines = page.read_text(encoding="utf-8").split("\n")
            for expected, printed in sorted(edits, key=lambda e: -e[0].first):
                lines[expected.first:expected.end] = [expected.indent + p if p else "" for p in printed]
            page.write_text("\n".join(lines), encoding="utf-8")
            print(f"updated {page.relative_to(ROOT) if page.is_relative_to(ROOT) else page}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("pages", nargs="*", help="Markdown files (default: README.md, docs/*.md, data/README.md)")
    parser.add_argument("--jaia-aie", default=str(ROOT / "build/release/apps/jaia-aie"),
                        help="the built command (default: %(default)s)")
    venv_python = ROOT / "build/python-venv/bin/python"  # scripts/python_test.sh's environment
    parser.add_argument("--python", default=str(venv_python) if venv_python.exists() else sys.executable,
                        help="the interpreter with the package installed (default: %(default)s)")
    parser.add_argument("--update", action="store_true", help="write the printed output into the pages")
    parser.add_argument("--list", action="store_true", help="list the examples and their markers, run none")
    args = parser.parse_args(argv)
    if args.pages:
        pages = [Path(p).resolve() for p in args.pages]
    else:
        pages = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md")) + [ROOT / "data/README.md"]
    try:
        parsed = [(page, parse_page(page)) for page in pages]
    except (PageError, OSError) as e:
        print(f"docs_examples: {e}", file=sys.stderr)
        return 2
    if args.list:
        for _, blocks in parsed:
            for block in blocks:
                state = f"skip ({block.skip})" if block.skip is not None else "runs"
                print(f"{block.where}: {block.kind}, {state}" + "".join(f"; run: {r}" for r in block.run))
        return 0
    if not Path(args.jaia_aie).is_file():
        print(f"docs_examples: {args.jaia_aie}: no such command (build it, or pass --jaia-aie)", file=sys.stderr)
        return 2
    started = time.monotonic()
    runner = Runner(args)
    for page, blocks in parsed:
        if blocks:
            runner.run_page(page, blocks)
    if args.update:
        runner.write_updates()
    print(f"docs examples: {runner.passed} passed, {runner.failures} failed, {runner.skipped} skipped "
          f"in {time.monotonic() - started:.0f} s")
    return 1 if runner.failures else 0


if __name__ == "__main__":
    sys.exit(main())
