"""`python -m jaia_aie_report DIR [DIR...] [--fleet PATH]`: what `jaia-aie report` runs.

Exit status as the command's (docs/cli.md): 0 written, 1 bad input or a missing dependency,
2 usage, 3 an internal error. Messages start with "jaia-aie: error:" like the command's own."""
import argparse
import sys


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="jaia-aie report",
        description="Write report.html into each replay output directory; with several, also "
                    "a fleet page linking them.")
    parser.add_argument("directories", nargs="+", metavar="OUT_DIR")
    parser.add_argument("--fleet", metavar="PATH",
                        help="the fleet page (default: fleet.html in the directories' common "
                             "parent; written when more than one directory is given)")
    parser.add_argument("-q", "--quiet", action="store_true", help="no closing line")
    arguments = parser.parse_args(argv)
    missing = [name for name in ("bokeh", "pandas", "numpy") if not _importable(name)]
    if missing:
        print(f"jaia-aie: error: report: Python {sys.executable} lacks {', '.join(missing)} "
              "(install them with `pip install bokeh pandas`, or point JAIA_AIE_PYTHON at an "
              "interpreter that has them, e.g. build/report-venv/bin/python made by "
              "scripts/demo.sh; docs/report.md)", file=sys.stderr)
        return 1
    from . import ReportError, write_fleet, write_report

    try:
        if len(arguments.directories) == 1 and arguments.fleet is None:
            written = [write_report(arguments.directories[0])]
        else:
            written = [write_fleet(arguments.directories, arguments.fleet)]
    except ReportError as error:
        print(f"jaia-aie: error: report: {error}", file=sys.stderr)
        return 1
    except OSError as error:
        print(f"jaia-aie: error: report: {error}", file=sys.stderr)
        return 1
    except Exception as error:  # a bug: the command's status 3, with what Python said
        import traceback

        traceback.print_exc()
        print(f"jaia-aie: internal error: report: {error!r}", file=sys.stderr)
        return 3
    if not arguments.quiet:
        for path in written:
            print(f"jaia-aie: report in {path}")
    return 0


def _importable(name: str) -> bool:
    import importlib.util

    return importlib.util.find_spec(name) is not None


if __name__ == "__main__":
    sys.exit(main())
