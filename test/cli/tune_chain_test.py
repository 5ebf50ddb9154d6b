"""The documented chain identify -> tune -> replay (issue 27, docs/tuning.md "The recipe").

`tune -c surge_model.json -o tuned.json` writes only what it chose, so that
`replay -c surge_model.json -c tuned.json` keeps the identified model (when tune wrote a complete
configuration, the later file put the paper's a = 0.66397, b = 1 back). Standard library only.

Arguments: JAIA_AIE DATA_DIR WORK_DIR.
"""

import json
import pathlib
import shutil
import subprocess
import sys

binary, data, work = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
failures = []


def run(*args):
    done = subprocess.run([binary, *map(str, args)], capture_output=True, text=True, timeout=120)
    if done.returncode != 0:
        sys.exit(f"FAIL: jaia-aie {' '.join(map(str, args))}: {done.stderr}")
    return done


def check(condition, message):
    if not condition:
        failures.append(message)


# The shipped log's first 3,000 rows (200 s): the chain is the point, not the search, and a
# third of the log is a third of tune's work (under the sanitizers 24 s -> 6 s for each tune).
log = work / "lake_turns_200s.csv"
log.write_text("".join((data / "lake_turns.csv").read_text().splitlines(keepends=True)[:3001]))
model_file, tuned_file = work / "surge_model.json", work / "tuned.json"
run("identify", "step", data / "tank_step.csv", "-o", model_file)
identified = json.loads(model_file.read_text())["surge"]["model"]
# Both channels, without the navigation filter: the chain is the point, and nav adds ~5 s.
report = json.loads(
    run("tune", log, "-c", model_file, "-o", tuned_file, "--channels",
        "surge,heading", "--json", "-q").stdout)
tuned = json.loads(tuned_file.read_text())

check("model" not in tuned.get("surge", {}), f"tuned.json sets the model: {tuned['surge']}")
check(set(tuned) <= {"surge", "heading", "navigation", "provenance"},
      f"tuned.json sets more than the tuned sections: {sorted(tuned)}")
provenance = tuned.get("provenance", {})
check(provenance.get("log") == str(log), f"provenance log: {provenance}")
check(provenance.get("config_files") == [str(model_file)], f"provenance files: {provenance}")
check(provenance.get("tuned") == ["surge", "heading"], f"provenance tuned: {provenance}")

out = work / "out"
chain = run("replay", log, "-c", model_file, "-c", tuned_file, "-o", out)
check("overrides" not in chain.stderr, f"the chain warned of an override: {chain.stderr}")
effective = json.loads((out / "summary.json").read_text())["config"]
for key in ("a", "b"):  # exact: the same decimal text parsed twice
    check(effective["surge"]["model"][key] == identified[key],
          f"surge.model.{key} = {effective['surge']['model'][key]}, identified {identified[key]}")
for channel in ("surge", "heading"):
    chosen = report["channels"][channel]["chosen"]
    check(effective[channel]["noise"]["V2"] == chosen["noise"]["V2"],
          f"{channel}.noise.V2 = {effective[channel]['noise']['V2']}, tune chose "
          f"{chosen['noise']['V2']}")
    check(effective[channel]["aie"]["Rd"] == chosen["aie"]["Rd"], f"{channel}.aie.Rd differs")
check(effective["surge"]["measurement"] == report["surge_measurement"], "surge.measurement")

# The tuned file alone is still a configuration -c accepts (on top of the defaults).
run("model", "-c", tuned_file)

# Tuned without the model file, the model is still not the tuned file's to set.
alone = work / "tuned_alone.json"
run("tune", log, "-o", alone, "--channels", "surge,heading", "-q")
check("model" not in json.loads(alone.read_text()).get("surge", {}), "tuned alone sets the model")
check(json.loads(alone.read_text())["provenance"]["config_files"] == [], "no base: no files")

for message in failures:
    print("FAIL:", message)
if failures:
    sys.exit(1)
print("tune chain: all checks passed")
