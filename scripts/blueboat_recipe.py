#!/usr/bin/env python3
"""docs/evaluation.md, "Real logs": the recipe of docs/tuning.md (identify, tune, evaluate) on the
BlueBoat runs of ../shared/realdata/ (not part of the repository).

    scripts/blueboat_recipe.py [--jaia-aie build/release/apps/jaia-aie] [--realdata DIR]

For each BlueBoat run, `jaia-aie identify log --channel surge` and `--channel heading` fit the
models to the run's own commands (`-o`; a channel whose fit is refused keeps the built-in model),
`jaia-aie tune -c MODELS` tunes on the run, and `jaia-aie evaluate --withhold -c MODELS -c TUNED`
gives the AIE's input correlations with the throttle and the rudder: "own models". Then the same
with the models identified on each of the other runs ("other runs' models": the median, the
lowest, and how many are below 0), since a model fitted to a run's own commands and judged by
them says little of a run it has not seen. Prints Markdown, with the warnings identify gave. Exits
0 with a notice when the folder is absent (a fresh clone has no ../shared)."""
import argparse
import json
import statistics
import sys
import tempfile
from pathlib import Path

from real_logs import BLOCKS, failure, run  # this folder: the withheld blocks, the CLI runner

ROOT = Path(__file__).resolve().parent.parent
CHANNELS = ("surge", "heading")
CORRELATIONS = ("surge_vs_throttle", "heading_vs_rudder")


def identify(exe, log, out):
    """The -c arguments of the models identified on `log`, and what identify said of them."""
    config, said = [], []
    for channel in CHANNELS:
        model = out / f"{log.stem}_{channel}.json"
        code, _, err = run(exe, "identify", "log", log, "--channel", channel, "-o", model)
        if code == 0:
            config += ["-c", model]
            said += [f"{channel}: {line.removeprefix('jaia-aie: ')}" for line in err
                     if line.startswith("jaia-aie: warning:")]
        else:
            why = failure(code, err).replace(str(model), model.name)
            said.append(f"{channel}: not identified ({why.removeprefix('jaia-aie: error: ')}); "
                        "the built-in model")
    return config, said


def correlations(exe, log, models, out, name):
    """The AIE's (surge, heading) input correlations after tune on `log` from `models`."""
    tuned = out / f"{log.stem}_{name}_tuned.json"
    code, _, err = run(exe, "tune", log, *models, "-o", tuned, "-q")
    if code != 0:
        sys.exit(f"{log}: tune: {failure(code, err)}")
    code, stdout, err = run(exe, "evaluate", log, "--withhold", "--withhold-blocks", *BLOCKS,
                            "--json", "-q", *models, "-c", tuned)
    if code != 0:
        sys.exit(f"{log}: evaluate: {failure(code, err)}")
    found = json.loads(stdout)["command_correlation"]
    return tuple(found[key]["aie"] for key in CORRELATIONS)


def spread(values):
    if not values:
        return "–"
    return (f"{statistics.median(values):.2f} / {min(values):.2f} / "
            f"{sum(v < 0 for v in values)}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--jaia-aie", default=ROOT / "build/release/apps/jaia-aie", type=Path)
    p.add_argument("--realdata", default=ROOT.parent / "shared/realdata", type=Path)
    a = p.parse_args()
    logs = sorted((a.realdata / "blueboat").glob("blueboat_*.csv"))
    if not logs:
        print(f"blueboat_recipe.py: {a.realdata}/blueboat is absent: nothing to measure (skipped)")
        return 0
    out = Path(tempfile.mkdtemp(prefix="jaia-aie-recipe-"))
    models = {log: identify(a.jaia_aie, log, out) for log in logs}
    print("| log | surge↔throttle: own models | other runs' models (median / lowest / below 0) "
          "| heading↔rudder: own models | other runs' models (median / lowest / below 0) |")
    print("|---|---|---|---|---|")
    own_all = []
    for log in logs:
        own = correlations(a.jaia_aie, log, models[log][0], out, "own")
        others = [correlations(a.jaia_aie, log, models[other][0], out, other.stem)
                  for other in logs if other != log]
        own_all.append(own)
        print(f"| {log.name} | {own[0]:.2f} | {spread([o[0] for o in others])} "
              f"| {own[1]:.2f} | {spread([o[1] for o in others])} |")
    print(f"\nOwn models, over {len(logs)} runs: the AIE's surge input against the throttle "
          f"median {statistics.median(o[0] for o in own_all):.2f} (min "
          f"{min(o[0] for o in own_all):.2f}), its heading input against the rudder median "
          f"{statistics.median(o[1] for o in own_all):.2f} (min {min(o[1] for o in own_all):.2f}).")
    print("\nWhat identify said:\n")
    for log in logs:
        for line in models[log][1]:
            print(f"- {log.name}, {line}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
