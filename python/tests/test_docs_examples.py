"""scripts/docs_examples.py (docs/testing.md, "Docs examples"), on pages this test writes: what
it runs, what it compares, what it refuses, and what --update writes. The commands are plain
shell and Python, so the test needs no build: --jaia-aie names a stand-in script."""
import importlib.util
import sys

import pytest

from conftest import ROOT

spec = importlib.util.spec_from_file_location("docs_examples", ROOT / "scripts" / "docs_examples.py")
docs_examples = importlib.util.module_from_spec(spec)
spec.loader.exec_module(docs_examples)

FENCE = "```"


@pytest.fixture
def run(tmp_path, capsys):
    """Writes page.md from text (~~~ for the fences) and runs the runner on it: (exit status, its
    report on stdout and stderr, the page after)."""
    fake_bin = tmp_path / "bin"
    fake_bin.mkdir()
    stand_in = fake_bin / "jaia-aie"
    stand_in.write_text("#!/bin/sh\necho \"stand-in $*\"\n")
    stand_in.chmod(0o755)

    def go(text, *options):
        page = tmp_path / "page.md"
        page.write_text(text.replace("~~~", FENCE))
        status = docs_examples.main([str(page), "--jaia-aie", str(stand_in), "--python", sys.executable,
                                     *options])
        report = capsys.readouterr()
        return status, report.out + report.err, page.read_text()

    return go


def test_a_number_matches_at_the_digits_shown():
    match = docs_examples.number_matches
    assert match("2.34", "2.3412") and match("2.34", "2.335") and match("2.34", "2.345")
    assert not match("2.34", "2.3451") and not match("2.34", "2.3349")
    assert match("1098", "1098") and not match("1098", "1099")
    assert match("1.5e-3", "0.00154") and not match("1.5e-3", "0.00156")
    # Printed with fewer digits than shown: the shown digits must still be right.
    assert match("2.340", "2.34") and not match("2.341", "2.34")


def test_lines_compare_text_exactly_spaces_as_one_and_numbers_by_digits():
    line = docs_examples.line_matches
    assert line("dS [m]   2.00   0.913   1098/1", "dS [m] 1.99691 0.91277 1098/1")
    assert not line("dS [m] 1.99 0.913 1098/1", "dS [m] 1.99691 0.91277 1098/1")  # 1.99691 is 2.00
    assert not line("dS [m] 1.99", "dtheta [m] 1.99")
    assert not line("nav 2.34", "nav 2.34 smooth 2.35")
    # A number glued to a word is text on both sides: a version or a file name is compared whole.
    assert line("lake_turns2.csv", "lake_turns2.csv") and not line("lake_turns2.csv", "lake_turns3.csv")


def test_an_ellipsis_line_stands_for_any_lines():
    out = docs_examples.output_matches
    assert out(["a", "...", "z"], ["a", "z"]) and out(["a", "...", "z"], ["a", "b", "c", "z"])
    assert not out(["a", "...", "z"], ["a", "b"]) and not out(["a"], ["a", "b"])


def test_console_sh_and_python_blocks_run_in_order_in_one_directory(run):
    status, report, _ = run(f"""# A page
~~~sh
echo 7.5 > made.txt
~~~
~~~
$ cat made.txt
7.5
$ jaia-aie replay x.csv
stand-in replay x.csv
~~~
~~~python
value = float(open("made.txt").read())
~~~
~~~python
print(f"twice: {{2 * value:.4f}}")
~~~
<!-- docs-example: output -->
~~~
twice: 15.0
~~~
<!-- docs-example: output of: ls data/README.md -->
~~~
data/README.md
~~~
""")
    assert status == 0, report
    assert "5 passed, 0 failed, 0 skipped" in report


def test_a_differing_output_fails_naming_page_line_and_first_differing_line(run):
    status, report, _ = run("""text
~~~
$ printf 'a 1.00\\nb 2.00\\n'
a 1.00
b 2.10
~~~
""")
    assert status == 1
    assert "page.md:2: 'printf 'a 1.00\\nb 2.00\\n'': the output differs" in report
    assert "(file lines 4-5) from its line 2" in report and "    - b 2.10" in report and "    + b 2.00" in report


def test_a_failing_command_fails_unless_marked(run):
    failing = """~~~
$ sh -c 'echo broken >&2; exit 3'
broken
~~~
"""
    status, report, _ = run(failing)
    assert status == 1 and "exited 3" in report
    status, report, _ = run("<!-- docs-example: fails -->\n" + failing)
    assert status == 0, report
    status, report, _ = run("~~~sh\nfalse\n~~~\n")
    assert status == 1 and "exit status 1" in report
    status, report, _ = run("~~~python\nraise ValueError('shown')\n~~~\n")
    assert status == 1 and "ValueError: shown" in report


def test_skip_needs_a_reason_and_run_prepares_or_replaces(run):
    status, report, _ = run("<!-- docs-example: skip -->\n~~~sh\ntrue\n~~~\n")
    assert status == 2
    status, report, _ = run("<!-- docs-example: skip () -->\n~~~sh\ntrue\n~~~\n")
    assert status == 2
    status, report, _ = run("""<!-- docs-example: skip (a long run) --> <!-- docs-example: run: echo short > r.txt -->
~~~sh
sleep 1000
~~~
~~~
$ cat r.txt
short
~~~
<!-- docs-example: run: logs = ["data/lake_turns.csv"] -->
~~~python
assert logs == ["data/lake_turns.csv"]
~~~
""")
    assert status == 0, report
    assert "SKIP" in report and "a long run" in report and "2 passed, 0 failed, 1 skipped" in report


def test_a_generated_region_is_compared_and_updated_with_its_blank_lines(run):
    page = """## Tables
<!-- docs-example: generated by: printf '| a | 1.25 |\\n| b | 7 |\\n'; echo progress >&2 -->

| a | 1.3 |
| b | 6 |

<!-- docs-example: end -->
after
"""
    status, report, _ = run(page)
    assert status == 1 and "from its line 2" in report
    status, report, after = run(page, "--update")
    assert status == 0, report
    assert after == page.replace("| b | 6 |", "| b | 7 |").replace("| a | 1.3 |", "| a | 1.25 |")


@pytest.mark.parametrize("page, message", [
    ("~~~sh\ntrue\n", "page.md:1: block not closed"),
    ("<!-- docs-example: sometimes -->\n~~~sh\ntrue\n~~~\n", "unknown docs-example marker 'sometimes'"),
    ("<!-- docs-example: skip (x) -->\nprose\n~~~sh\ntrue\n~~~\n", "must come right before a fenced block"),
    ("~~~\n$ true\n~~~\n<!-- docs-example: output -->\n~~~\nx\n~~~\n", "an output block is a bare fence"),
    ("~~~console\nfoo\n$ true\n~~~\n", "page.md:2: a console block's output must follow"),
    ("<!-- docs-example: generated by: true -->\ntext\n", "page.md:1: 'generated by:' without its"),
    ("text\n<!-- docs-example: end -->\n~~~sh\ntrue\n~~~\n", "'<!-- docs-example: end -->' without its"),
])
def test_a_malformed_page_is_refused_with_its_line(run, page, message):
    status, report, _ = run(page)
    assert status == 2 and message in report


def test_update_writes_what_was_printed_where_it_differs_and_keeps_what_matches(run):
    page = """Intro.

~~~
$ printf 'n 2.3412\\nm 5\\n'
n 2.34
m 4
~~~

  ~~~python
  print("value 1.5")
  ~~~
  <!-- docs-example: output -->
  ~~~
  value 9
  ~~~
"""
    status, report, after = run(page, "--update")
    assert status == 0, report
    assert after == page.replace("~~~", FENCE).replace("n 2.34\nm 4", "n 2.3412\nm 5").replace(
        "  value 9", "  value 1.5")
    # What matched stays as written: a run that agrees rewrites nothing.
    status, report, again = run(after.replace(FENCE, "~~~"), "--update")
    assert status == 0 and again == after and "UPDATE" not in report
