#!/usr/bin/env python3
"""More consumer-grade copies of the RTK USV's runs, with other random draws, to see how the
real-log goals on the copies (docs/evaluation.md, "Real logs") vary with the draw alone.

    scripts/consumer_copies.py --out DIR [--realdata DIR] [--seeds 1 2 3]
    build/python-venv/bin/python scripts/real_logs.py --heading-only --realdata DIR

../shared/realdata/ holds one consumer copy of each RTK log; its README gives the model that
made them. This writes, for each RTK log `<stamp>.nmea` and each seed S, `DIR/rtk-usv/
<stamp>s<S>_consumer.nmea` and the matching `<stamp>s<S>_truth.csv` (the published truth file,
unchanged), in the published copies' layout: GGA (quality 1, HDOP 1.1–1.6) and RMC at the RTK
epochs, two $HCHDT after each epoch (10 Hz, also through drop-outs). The model, from the
README, with the two figures it leaves open measured on the published copies (compass minus
truth; gaps in the fixes):
  - each fix: + white noise 1.49 m + a first-order Gauss–Markov error (σ 1.5 m, τ 120 s), per
    axis;
  - SOG / COG: the truth's velocity (the centred difference of its positions: the published
    copies' SOG / COG are that + 0.05 m/s per axis, sd 0.050 m/s, against 0.055 m/s from the RTK
    receiver's own RMC velocity) + 0.05 m/s of white noise per axis;
  - drop-outs of 3–15 s (uniform), starting at random, one per 70 s on average (the published
    copies: 4–18 per run, 9 s long on average);
  - the compass: the truth's heading + a constant bias (σ 1.5°) + a random walk (0.002 °²/s:
    the published copies' slow error grows by 0.04–0.11 °² in 30 s, 0.09–0.29 °² in 100 s) +
    white 1°, at 0.1° resolution.
The draws are not the data set's (its generator is not published), so these copies test how
the filter's figures spread over draws of the same model, not the held-out runs themselves.
The copies are derived from files without a licence: write them outside the repository.
Exits 0 with a notice when the RTK logs are absent (a fresh clone has no ../shared).
"""
import argparse
import math
import random
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

FIX_WHITE_M = 1.49
FIX_MARKOV_M = 1.5
FIX_MARKOV_TAU_S = 120.0
VELOCITY_WHITE_MPS = 0.05
DROPOUT_RATE_PER_S = 1.0 / 70.0
DROPOUT_S = (3.0, 15.0)
COMPASS_BIAS_DEG = 1.5
COMPASS_WALK_DEG2_PER_S = 0.002
COMPASS_WHITE_DEG = 1.0
COMPASS_PERIOD_S = 0.1
KNOT_MPS = 1852.0 / 3600.0
# WGS84: metres per degree of latitude and longitude near a latitude (the errors are metres).
WGS84_A_M, WGS84_E2 = 6378137.0, 6.69437999014e-3


def checksum(body):
    value = 0
    for char in body:
        value ^= ord(char)
    return f"${body}*{value:02X}"


def degrees_minutes(value, positive, negative, degree_digits):
    hemisphere = positive if value >= 0 else negative
    value = abs(value)
    degrees = int(value)
    minutes = round((value - degrees) * 60.0, 8)
    if minutes >= 60.0:  # rounded up to the next degree: ddmm never shows 60 minutes
        degrees, minutes = degrees + 1, 0.0
    return f"{degrees:0{degree_digits}d}{minutes:011.8f}", hemisphere


def from_degrees_minutes(field, hemisphere):
    value = float(field)
    degrees = int(value / 100)
    decimal = degrees + (value - 100 * degrees) / 60.0
    return -decimal if hemisphere in "SW" else decimal


def seconds_of_day(field):
    return int(field[:2]) * 3600 + int(field[2:4]) * 60 + float(field[4:])


def read_rtk_epochs(path):
    """(time field, time of day [s], lat, lon, RMC's date) per epoch with both GGA and RMC."""
    gga, epochs = {}, []
    for line in path.read_text().splitlines():
        fields = line.split("*")[0].split(",")
        if fields[0].endswith("GGA") and fields[1] and fields[2]:
            gga[fields[1]] = (from_degrees_minutes(fields[2], fields[3]),
                              from_degrees_minutes(fields[4], fields[5]))
        elif fields[0].endswith("RMC") and fields[1] in gga and fields[2] == "A":
            lat, lon = gga.pop(fields[1])
            epochs.append((fields[1], seconds_of_day(fields[1]), lat, lon, fields[9]))
    if not epochs:
        sys.exit(f"{path}: no epoch with both GGA and a valid RMC")
    return epochs


def read_truth(path):
    """The truth's times, continuous heading [deg] and velocity (north, east) [m/s]: the centred
    difference of its positions (one-sided at the ends)."""
    times, headings, positions = [], [], []
    with path.open() as f:
        next(f)
        for line in f:
            t, lat, lon, heading = map(float, line.split(","))
            times.append(t)
            headings.append(heading)
            positions.append((lat, lon))
    unwrapped = [headings[0]]  # continuous, so that interpolation never crosses 0/360
    for h in headings[1:]:
        unwrapped.append(unwrapped[-1] + (h - unwrapped[-1] + 180.0) % 360.0 - 180.0)
    velocities = []
    for i in range(len(times)):
        before, after = max(i - 1, 0), min(i + 1, len(times) - 1)
        per_lat, per_lon = metres_per_degree(positions[i][0])
        dt = times[after] - times[before]
        velocities.append(
            ((positions[after][0] - positions[before][0]) * per_lat / dt,
             (positions[after][1] - positions[before][1]) * per_lon / dt) if dt > 0 else (0, 0))
    return times, unwrapped, velocities


def interpolate(times, values, t, start):
    """values (numbers or tuples) at t, linear between the samples (times ascending) and held
    beyond them, searching from index start; returns (value, index)."""
    i = start
    while i + 1 < len(times) and times[i + 1] < t:
        i += 1
    if i + 1 >= len(times) or t <= times[i]:
        return values[i], i
    w = (t - times[i]) / (times[i + 1] - times[i])
    if isinstance(values[i], tuple):
        return tuple(a + w * (b - a) for a, b in zip(values[i], values[i + 1])), i
    return values[i] + w * (values[i + 1] - values[i]), i


def metres_per_degree(lat_deg):
    s = math.sin(math.radians(lat_deg))
    w = math.sqrt(1.0 - WGS84_E2 * s * s)
    meridian = WGS84_A_M * (1.0 - WGS84_E2) / w**3
    normal = WGS84_A_M / w
    return math.radians(meridian), math.radians(normal * math.cos(math.radians(lat_deg)))


def dropouts(rng, start, end):
    spans, t = [], start
    while True:
        t += rng.expovariate(DROPOUT_RATE_PER_S)
        if t >= end:
            return spans
        length = rng.uniform(*DROPOUT_S)
        spans.append((t, t + length))
        t += length


def write_copy(epochs, truth, seed, out_path):
    times, headings, velocities = truth
    rng = random.Random(seed)
    spans = dropouts(rng, epochs[0][1], epochs[-1][1])
    markov = [rng.gauss(0.0, FIX_MARKOV_M) for _ in range(2)]
    bias = rng.gauss(0.0, COMPASS_BIAS_DEG)
    walk, previous_t, truth_index, span_index = 0.0, epochs[0][1], 0, 0
    lines = []
    for time_field, t, lat, lon, date in epochs:
        dt = t - previous_t
        phi = math.exp(-dt / FIX_MARKOV_TAU_S)
        markov = [phi * b + math.sqrt(1.0 - phi * phi) * FIX_MARKOV_M * rng.gauss(0.0, 1.0)
                  for b in markov]
        walk += math.sqrt(COMPASS_WALK_DEG2_PER_S * dt) * rng.gauss(0.0, 1.0)
        previous_t = t
        while span_index < len(spans) and spans[span_index][1] < t:
            span_index += 1
        dropped = span_index < len(spans) and spans[span_index][0] <= t
        north, east = (m + rng.gauss(0.0, FIX_WHITE_M) for m in markov)
        if not dropped:
            per_lat, per_lon = metres_per_degree(lat)
            lat_text, ns = degrees_minutes(lat + north / per_lat, "N", "S", 2)
            lon_text, ew = degrees_minutes(lon + east / per_lon, "E", "W", 3)
            hdop = rng.uniform(1.1, 1.6)
            lines.append(checksum(f"GPGGA,{time_field},{lat_text},{ns},{lon_text},{ew},1,09,"
                                  f"{hdop:.1f},3.4,M,-1.3,M,,"))
            (v_north, v_east), _ = interpolate(times, velocities, t, truth_index)
            v_north += rng.gauss(0.0, VELOCITY_WHITE_MPS)
            v_east += rng.gauss(0.0, VELOCITY_WHITE_MPS)
            sog = math.hypot(v_north, v_east) / KNOT_MPS
            cog = math.degrees(math.atan2(v_east, v_north)) % 360.0
            lines.append(checksum(f"GPRMC,{time_field},A,{lat_text},{ns},{lon_text},{ew},"
                                  f"{sog:.3f},{cog:.1f},{date},3.4,W,A"))
        for k in range(2):  # 10 Hz: the epoch and 0.1 s after it (HDT carries no time)
            heading, truth_index = interpolate(times, headings, t + k * COMPASS_PERIOD_S,
                                               truth_index)
            reading = (heading + bias + walk + rng.gauss(0.0, COMPASS_WHITE_DEG)) % 360.0
            lines.append(checksum(f"HCHDT,{round(reading, 1) % 360.0:.1f},T"))
    temporary = out_path.with_name(out_path.name + ".part")
    temporary.write_text("\r\n".join(lines) + "\r\n")
    temporary.replace(out_path)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--realdata", default=ROOT.parent / "shared/realdata", type=Path)
    p.add_argument("--out", required=True, type=Path, help="a folder outside the repository")
    p.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3])
    a = p.parse_args()
    source = a.realdata / "rtk-usv"
    logs = sorted(log for log in source.glob("*.nmea") if "_" not in log.stem)
    if not logs:
        print(f"consumer_copies.py: no RTK logs in {source}: nothing to copy (skipped)")
        return 0
    if a.out.resolve().is_relative_to(ROOT):
        sys.exit(f"consumer_copies.py: {a.out} is inside the repository; the copies are derived "
                 "from files without a licence and must stay out of it")
    (a.out / "rtk-usv").mkdir(parents=True, exist_ok=True)
    for log in logs:
        truth_path = source / f"{log.stem}_truth.csv"
        epochs, truth = read_rtk_epochs(log), read_truth(truth_path)
        for seed in a.seeds:
            name = f"{log.stem}s{seed}"
            # One stream per run and seed, so that adding a seed leaves the others' copies alone.
            write_copy(epochs, truth, f"{log.stem}/{seed}", a.out / "rtk-usv" /
                       f"{name}_consumer.nmea")
            shutil.copyfile(truth_path, a.out / "rtk-usv" / f"{name}_truth.csv")
        print(f"{log.name}: {len(a.seeds)} copies")
    return 0


if __name__ == "__main__":
    sys.exit(main())
