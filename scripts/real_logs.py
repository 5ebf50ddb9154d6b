#!/usr/bin/env python3
"""docs/evaluation.md, "Real logs": the figures on the real logs in ../shared/realdata/ (not part
of the repository; see its README), regenerated with the CLI.

    scripts/real_logs.py [--jaia-aie build/release/apps/jaia-aie] [--realdata DIR] [--out DIR]

For each BlueBoat run (native CSV with throttle_pct and rudder_pct) and each RTK USV log (NMEA
0183, read once the tool reads NMEA; listed as not read before), with the built-in
configuration and after `jaia-aie tune` on that run: `jaia-aie evaluate --withhold` (GPS fixes
hidden 5 s in every 30 s; the forward filter's, the smoother's and the straight line's RMS
error against them, the share inside the 95 % ellipse) and the correlation of each input
estimate with its command. Prints Markdown. Exits 0 with a notice when the folder is absent
(a fresh clone has no ../shared)."""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# 5 s hidden in every 30 s: the BlueBoat's shortest runs (45 s) get a block.
BLOCKS = ("5", "30")


def run(exe, *args):
    done = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
    return done.returncode, done.stdout, done.stderr.strip().splitlines()


def withheld(exe, log, config=None):
    args = ["evaluate", log, "--withhold", "--withhold-blocks", *BLOCKS, "--json", "-q"]
    args += ["-c", config] if config else []
    code, out, err = run(exe, *args)
    return json.loads(out) if code == 0 else (err[-1] if err else f"exit {code}")


def fmt(v, digits=2):
    return "–" if v is None else f"{v:.{digits}f}"


def corr(result, name, estimator):
    return result["command_correlation"].get(name, {}).get(estimator)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--jaia-aie", default=ROOT / "build/release/apps/jaia-aie", type=Path)
    p.add_argument("--realdata", default=ROOT.parent / "shared/realdata", type=Path)
    p.add_argument("--out", type=Path, help="keep the tuned configurations here")
    a = p.parse_args()
    if not a.realdata.is_dir():
        print(f"real_logs.py: {a.realdata} is absent: nothing to measure (skipped)")
        return 0
    out = a.out or Path(tempfile.mkdtemp(prefix="jaia-aie-real-"))
    out.mkdir(parents=True, exist_ok=True)
    logs = sorted((a.realdata / "blueboat").glob("blueboat_*.csv"))
    logs += sorted(p for p in (a.realdata / "rtk-usv").glob("*.nmea"))
    print("| log | config | withheld fixes | nav RMS [m] | smooth RMS [m] | straight line [m] "
          "| inside 95 % (nav / smooth) | surge↔throttle AIE / augKF | heading↔rudder AIE / augKF "
          "| heading offset |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    surge, heading, unread, reason = [], [], [], ""
    for log in logs:
        base = withheld(a.jaia_aie, log)
        if isinstance(base, str):
            unread.append(log.name)
            reason = base
            continue
        tuned_config = out / f"{log.stem}_tuned.json"
        code, stdout, err = run(a.jaia_aie, "tune", log, "-o", tuned_config, "--json", "-q")
        tuned = withheld(a.jaia_aie, log, tuned_config) if code == 0 else (err[-1] if err else "")
        offset = "–"
        if code == 0:
            h = json.loads(stdout).get("heading_offset", {})
            if "estimate_deg" in h:
                offset = f"{h['estimate_deg']:.1f}°" + (" (written)" if h["applied"] else "")
        for name, r in (("defaults", base), ("tuned", tuned)):
            if isinstance(r, str):
                print(f"| {log.name} | {name} | tune failed: {r} | | | | | | | |")
                continue
            w = r["withheld"]
            e, i = w["position_rmse_m"], w["inside_95_ellipse"]
            print(f"| {log.name} | {name} | {w['scored']} | {fmt(e['nav'])} | {fmt(e['smooth'])} "
                  f"| {fmt(e['raw_interpolation'])} | {fmt(i['nav'])} / {fmt(i['smooth'])} "
                  f"| {fmt(corr(r, 'surge_vs_throttle', 'aie'))} / "
                  f"{fmt(corr(r, 'surge_vs_throttle', 'augkf'))} "
                  f"| {fmt(corr(r, 'heading_vs_rudder', 'aie'))} / "
                  f"{fmt(corr(r, 'heading_vs_rudder', 'augkf'))} "
                  f"| {offset if name == 'tuned' else ''} |")
            if name == "tuned" and corr(r, "surge_vs_throttle", "aie") is not None:
                surge.append(corr(r, "surge_vs_throttle", "aie"))
                heading.append(corr(r, "heading_vs_rudder", "aie"))
    if unread:
        print(f"\nNot read by this build ({len(unread)}): {', '.join(unread)}; the first said: "
              f"{reason}")
    if surge:
        print(f"\nAfter tune, over {len(surge)} runs with commands: the AIE's surge input against "
              f"the throttle median {statistics.median(surge):.2f} (min {min(surge):.2f}), its "
              f"heading input against the rudder median {statistics.median(heading):.2f} "
              f"(min {min(heading):.2f}).")
    return 0


if __name__ == "__main__":
    sys.exit(main())
