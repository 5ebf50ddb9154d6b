#!/usr/bin/env python3
"""docs/configuration.md's generated tables: the rows of each section whose parameters are
declared once in the code (src/config/config_parameters.hpp), as `jaia-aie model --config-table
SECTION` prints them, between the page's markers

    <!-- generated: jaia-aie model --config-table SECTION -->
    ...
    <!-- end of generated table -->

  scripts/config_table.py JAIA_AIE [DOC]            check: exit 1 with a diff on any difference
  scripts/config_table.py --write JAIA_AIE [DOC]    regenerate the tables in place
"""
import difflib
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
BLOCK = re.compile(r"(<!-- generated: jaia-aie model --config-table (\w+) -->\n)(.*?)"
                   r"(<!-- end of generated table -->)", re.S)


def main(argv):
    write = "--write" in argv
    args = [a for a in argv if a != "--write"]
    if not args:
        sys.exit(__doc__)
    binary = args[0]
    doc = pathlib.Path(args[1]) if len(args) > 1 else ROOT / "docs" / "configuration.md"
    text = doc.read_text(encoding="utf-8")
    blocks = list(BLOCK.finditer(text))
    if not blocks:
        sys.exit(f"{doc}: no generated table (marker '<!-- generated: jaia-aie model "
                 "--config-table SECTION -->')")

    def generated(match):
        table = subprocess.run([binary, "model", "--config-table", match.group(2)], check=True,
                               capture_output=True, text=True).stdout
        return match.group(1) + table + match.group(4)

    expected = BLOCK.sub(generated, text)
    if expected == text:
        print(f"{doc}: {len(blocks)} generated table(s) match the declarations")
        return 0
    if write:
        doc.write_text(expected, encoding="utf-8")
        print(f"{doc}: regenerated")
        return 0
    sys.stdout.writelines(difflib.unified_diff(text.splitlines(True), expected.splitlines(True),
                                               str(doc), "the declarations"))
    print(f"\n{doc} differs from the parameters' declarations (src/config/*_parameters.cpp). "
          f"Edit the declaration, then regenerate: python3 scripts/config_table.py --write "
          f"{binary}")
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
