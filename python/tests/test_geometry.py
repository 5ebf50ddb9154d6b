"""The tangent plane, the angle helpers and the grid's rule as bound from the C++ library
(python/src/geometry.cpp): against independent references (GeographicLib's LocalCartesian
formulae in extended precision, hand-computed cases, exact rational arithmetic, a plain
re-statement of the documented grid rule) and against replay's own columns."""
import bisect
import math
from fractions import Fraction

import numpy as np
import pandas as pd
import pytest

import jaia_aie
from conftest import DATA, REPLAY_LOGS

A = 6378137.0  # WGS-84, as GeographicLib's Constants::WGS84_a() / WGS84_f()
F = 1.0 / 298.257223563
E2 = F * (2.0 - F)

# The reference computes in extended precision where numpy has it (x86's 80-bit long double):
# its ECEF coordinates are Earth-sized (6.4e6 m), so each of its dozen roundings costs a few ulps
# of that (1e-12 m with 80 bits, 1e-8 m without). The library's own rounding: its one difference
# of large numbers is scaled by e² (6.7e-3 × an ulp of 6.4e6 m: 6e-12 m, as seen), and east
# scales with cos φ, whose relative error from φ's last bit grows as tan φ (near a pole); 16
# ulps of the distance allowed on top (about 4 seen).
REFERENCE_TOLERANCE_M = 12 * 6.4e6 * float(np.finfo(np.longdouble).eps)


def plane_tolerance_m(lat0_deg, distance_m):
    relative = 16 * np.finfo(np.float64).eps * (1 + abs(math.tan(math.radians(lat0_deg))))
    return REFERENCE_TOLERANCE_M + 2e-11 + relative * distance_m


def local_cartesian_en(lat0, lon0, lat, lon):
    """GeographicLib LocalCartesian::Forward at height 0: geodetic -> ECEF -> ENU by the
    rotation at the origin (east, north; up dropped), in long double."""
    def ecef(lat_deg, lon_deg):
        phi, lam = np.radians(np.longdouble(lat_deg)), np.radians(np.longdouble(lon_deg))
        n = np.longdouble(A) / np.sqrt(1 - np.longdouble(E2) * np.sin(phi) ** 2)
        return (n * np.cos(phi) * np.cos(lam), n * np.cos(phi) * np.sin(lam),
                n * (1 - np.longdouble(E2)) * np.sin(phi))

    x0, y0, z0 = ecef(lat0, lon0)
    x, y, z = ecef(np.asarray(lat), np.asarray(lon))
    dx, dy, dz = x - x0, y - y0, z - z0
    phi0, lam0 = np.radians(np.longdouble(lat0)), np.radians(np.longdouble(lon0))
    east = -np.sin(lam0) * dx + np.cos(lam0) * dy
    north = (-np.sin(phi0) * np.cos(lam0) * dx - np.sin(phi0) * np.sin(lam0) * dy +
             np.cos(phi0) * dz)
    return north.astype(np.float64), east.astype(np.float64)


# Origins: the shipped logs' lake, the equator, the south, near a pole, across ±180° longitude.
ORIGINS = [(35.4306, -82.2046), (0.0, 0.0), (-41.3, 174.8), (89.5, 10.0), (12.0, 179.99)]


@pytest.mark.parametrize("lat0,lon0", ORIGINS)
def test_tangent_plane_matches_local_cartesian(lat0, lon0):
    rng = np.random.default_rng(20261223)
    # Points up to ~14 km away (the runs are hundreds of metres), longitudes beyond ±180 wrapped.
    lat = np.clip(lat0 + rng.uniform(-0.09, 0.09, 400), -90.0, 90.0)
    lon = lon0 + rng.uniform(-0.09, 0.09, 400) / max(math.cos(math.radians(lat0)), 0.1)
    north, east = jaia_aie.TangentPlane(lat0, lon0).forward(lat, lon)
    ref_north, ref_east = local_cartesian_en(lat0, lon0, lat, lon)
    tolerance = plane_tolerance_m(lat0, np.hypot(ref_north, ref_east))
    assert (np.abs(north - ref_north) <= tolerance).all()
    assert (np.abs(east - ref_east) <= tolerance).all()


def test_tangent_plane_hand_computed_cases():
    plane = jaia_aie.TangentPlane(0.0, 0.0)
    assert plane.forward(0.0, 0.0) == (0.0, 0.0)
    # Along the equator: the point is (a cos λ, a sin λ, 0) in ECEF; east is a sin λ, north 0.
    north, east = plane.forward(0.0, 0.5)
    assert north == 0.0 and abs(east - A * math.sin(math.radians(0.5))) <= 1e-9
    # Along the prime meridian: north is Z = N (1 - e²) sin φ, east 0.
    phi = math.radians(0.5)
    north, east = plane.forward(0.5, 0.0)
    assert east == 0.0
    assert abs(north - A / math.sqrt(1 - E2 * math.sin(phi) ** 2) * (1 - E2) * math.sin(phi)) \
        <= 1e-9  # 55 km: 1e-9 m is 2e-14 relative, a few roundings
    assert (plane.origin_lat_deg, plane.origin_lon_deg) == (0.0, 0.0)


def test_tangent_plane_reverse_inverts_forward():
    rng = np.random.default_rng(7)
    plane = jaia_aie.TangentPlane(35.4306, -82.2046)
    north, east = rng.uniform(-5000, 5000, 500), rng.uniform(-5000, 5000, 500)
    lat, lon = plane.reverse(north, east)
    back_north, back_east = plane.forward(lat, lon)
    # The point's latitude and longitude are doubles (1 ulp of 82° is 1.4e-14°, 1.6e-9 m): the
    # round trip returns to within that, not better.
    assert np.abs(back_north - north).max() <= 1e-8
    assert np.abs(back_east - east).max() <= 1e-8
    # No point of the ellipsoid projects 10 000 km east; non-finite input: NaN.
    assert all(math.isnan(v) for v in plane.reverse(0.0, 1e7))
    assert all(math.isnan(v) for v in plane.reverse(math.nan, 0.0))


def test_tangent_plane_arguments():
    plane = jaia_aie.TangentPlane(10.0, 20.0)
    north, east = plane.forward([10.0, 10.001], 20.0)  # a number broadcasts against an array
    assert north.shape == east.shape == (2,) and north[0] == 0.0
    grid = plane.forward(np.full((2, 3), 10.0), np.full((2, 3), 20.0))
    assert grid[0].shape == (2, 3)
    assert plane.forward(10.0, lon_deg=20.0) == plane.forward(lat_deg=10.0, lon_deg=20.0)
    assert jaia_aie.angle_difference_deg(from_deg=10.0, to_deg=350.0) == -20.0
    with pytest.raises(TypeError, match=r"takes the arguments \(to_deg, from_deg\)"):
        jaia_aie.angle_difference_deg(1.0, 2.0, 3.0)
    assert all(math.isnan(v) for v in plane.forward(math.nan, 20.0))  # no fix: no position
    with pytest.raises(ValueError, match=r"lat_deg\[1\] = 95.0+ is outside \[-90, 90\]"):
        plane.forward([10.0, 95.0], [20.0, 20.0])
    with pytest.raises(ValueError, match="broadcast"):
        plane.forward([1.0, 2.0], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="origin"):
        jaia_aie.TangentPlane(91.0, 0.0)
    with pytest.raises(TypeError, match="lat_deg"):
        plane.forward("north", 0.0)


def exact_turn(to_deg, from_deg, full=Fraction(360)):
    """The double difference to - from (as the library takes it) wrapped exactly into
    (-full/2, full/2]: x - full · ceil((x - full/2) / full)."""
    x = Fraction(to_deg - from_deg)
    return float(x - full * math.ceil((x - full / 2) / full))


def test_angle_difference_edges():
    for to, frm, expected in [(180, 0, 180), (-180, 0, 180), (0, 180, 180), (0, -180, -180 + 360),
                              (540, 0, 180), (-540, 0, 180), (190, 0, -170), (10, 350, 20),
                              (350, 10, -20), (359.5, -0.5, 0), (720, 0, 0)]:
        assert jaia_aie.angle_difference_deg(to, frm) == expected, (to, frm)
    # Just inside the edges stays inside: the half-open interval (-180, 180].
    below = math.nextafter(-180.0, 0.0)
    assert jaia_aie.angle_difference_deg(below, 0.0) == below
    assert jaia_aie.angle_difference_deg(math.nextafter(180.0, 0.0), 0.0) < 180.0
    assert math.isnan(jaia_aie.angle_difference_deg(math.nan, 0.0))
    assert jaia_aie.wrap_pi(math.pi) == math.pi and jaia_aie.wrap_pi(-math.pi) == math.pi
    assert jaia_aie.angle_difference_rad(-math.pi / 2, math.pi / 2) == math.pi
    assert jaia_aie.wrap_360(-1e-20) == 0.0  # -tiny + 360 rounds to 360: still in [0, 360)
    assert jaia_aie.wrap_360(360.0) == 0.0 and jaia_aie.wrap_360(-90.0) == 270.0
    assert jaia_aie.wrap_180(180.0) == -180.0 and jaia_aie.wrap_180(-180.0) == -180.0


def test_angle_difference_against_exact_arithmetic():
    rng = np.random.default_rng(11)
    to = np.concatenate([rng.uniform(-1e4, 1e4, 2000), rng.integers(-4, 5, 200) * 180.0])
    frm = np.concatenate([rng.uniform(-1e4, 1e4, 2000), rng.integers(-4, 5, 200) * 90.0])
    got = jaia_aie.angle_difference_deg(to, frm)
    # remainder() is exact, so the library's result equals the exact one bit for bit.
    assert got.tolist() == [exact_turn(a, b) for a, b in zip(to.tolist(), frm.tolist())]
    radians = rng.uniform(-100.0, 100.0, 2000)
    two_pi = Fraction(2 * math.pi)  # the double 2π the library wraps by (2 × the double π)
    assert jaia_aie.wrap_pi(radians).tolist() == [exact_turn(r, 0.0, two_pi) for r in
                                                  radians.tolist()]
    wrapped = jaia_aie.wrap_360(to)
    assert ((wrapped >= 0.0) & (wrapped < 360.0)).all()
    # fmod is exact, adding 360 rounds once: within an ulp of 360 (5.7e-14) of an exact turn.
    turns = (to - wrapped) / 360.0
    assert np.abs(turns - np.round(turns)).max() * 360.0 <= 6e-14 * (1 + np.abs(to).max() / 360)


def rule(times, values, t, max_gap, kind):
    """The grid rule re-stated from docs/algorithm.md §2 on sorted samples without duplicates:
    the sample at t, else the linear interpolation of the two that bracket t within max_gap
    (angles along the shorter arc), else NaN; 'hold': the newest sample at or before t."""
    i = bisect.bisect_right(times, t) - 1
    if i < 0:
        return math.nan
    if kind == "hold" or times[i] == t:
        return values[i] % 360.0 if kind == "angle_deg" else values[i]
    if i + 1 >= len(times) or times[i + 1] - times[i] > max_gap:
        return math.nan
    fraction = (t - times[i]) / (times[i + 1] - times[i])
    if kind == "angle_deg":
        return (values[i] + fraction * exact_turn(values[i + 1], values[i])) % 360.0
    return values[i] + fraction * (values[i + 1] - values[i])


@pytest.mark.parametrize("kind", ["linear", "angle_deg", "hold"])
def test_resample_follows_the_documented_rule(kind):
    rng = np.random.default_rng({"linear": 1, "angle_deg": 2, "hold": 3}[kind])
    # Irregular samples with gaps longer than max_gap (2 s), repeated times and missing values.
    steps = rng.choice([0.0, 0.1, 0.2, 0.7, 3.5], size=600, p=[0.05, 0.4, 0.4, 0.1, 0.05])
    times = 5.0 + np.cumsum(steps)
    values = rng.uniform(0.0, 360.0, times.size)
    values[rng.random(times.size) < 0.05] = np.nan
    grid = np.concatenate([[0.0, 4.99], np.arange(5.0, times[-1] + 3.0, 0.546), times[::37]])
    grid.sort()
    got = jaia_aie.resample(times, values, grid, kind, 2.0)
    # The reference's samples: NaN is no sample, and the later of two at one time counts.
    kept = {}
    for t, v in zip(times.tolist(), values.tolist()):
        if not math.isnan(v):
            kept[t] = v
    ref_t, ref_v = list(kept), list(kept.values())
    expected = [rule(ref_t, ref_v, t, 2.0, kind) for t in grid.tolist()]
    got = got.tolist()
    assert [math.isnan(v) for v in got] == [math.isnan(v) for v in expected]
    pairs = [(g, e) for g, e in zip(got, expected) if not math.isnan(e)]
    if kind == "angle_deg":
        # The last step wraps into [0, 360): C++'s fmod + 360 and Python's % round differently
        # by at most an ulp of 360.
        assert max(abs(exact_turn(g, e)) for g, e in pairs) <= 6e-14
        assert all(0.0 <= g < 360.0 for g, _ in pairs)
    else:
        assert all(g == e for g, e in pairs)  # the same two operations: the same bits
    # Both branches were taken: about half the grid lies in gaps (a held value has none).
    valid = sum(1 for g in got if not math.isnan(g))
    assert 0.3 * len(got) < valid < (len(got) if kind == "hold" else 0.8 * len(got))


def test_resample_max_gap_and_arguments():
    times, values = [0.0, 1.0, 4.0], [0.0, 2.0, 8.0]
    assert jaia_aie.resample(times, values, [0.5, 2.0, 4.0, 5.0], max_gap_s=2.0).tolist()[::2] == \
        [1.0, 8.0]
    assert math.isnan(jaia_aie.resample(times, values, [2.0])[0])  # the default 2 s gap
    assert jaia_aie.resample(times, values, [2.0], max_gap_s=math.inf)[0] == 4.0
    assert jaia_aie.resample([0.0, 1.0], [350.0, 10.0], [0.75], "angle_deg")[0] == 5.0
    with pytest.raises(ValueError, match=r"times_s\[2\] = 0.5.* times must not decrease"):
        jaia_aie.resample([0.0, 1.0, 0.5], [1.0, 2.0, 3.0], [0.0])
    with pytest.raises(ValueError, match=r"grid_times_s\[0\] is not finite"):
        jaia_aie.resample([0.0], [1.0], [math.nan])
    with pytest.raises(ValueError, match="kind: expected 'linear', 'angle_deg' or 'hold'"):
        jaia_aie.resample([0.0], [1.0], [0.0], "cubic")
    with pytest.raises(ValueError, match="differ in length"):
        jaia_aie.resample([0.0, 1.0], [1.0], [0.0])
    with pytest.raises(ValueError, match="max_gap_s must be >= 0"):
        jaia_aie.resample([0.0], [1.0], [0.0], max_gap_s=-1.0)
    with pytest.raises(ValueError, match=r"values\[0\] is infinite"):
        jaia_aie.resample([0.0], [math.inf], [0.0])
    with pytest.raises(TypeError, match="grid_times_s: expected a 1-D array"):
        jaia_aie.resample([0.0], [1.0], [[0.0]])


@pytest.mark.parametrize("name", REPLAY_LOGS)
def test_geometry_reproduces_the_replay(name):
    """The plane at the first fix and the grid rule give replay's measured columns: the track
    bit for bit, the heading to its radian round trip."""
    estimates, summary = jaia_aie.replay(DATA / name, warnings=False)
    log = pd.read_csv(DATA / name)
    assert log["time_s"].iloc[0] == 0.0  # so the log's times are the reader's relative times
    grid = estimates["log_time_s"].to_numpy()
    fixes = log.dropna(subset=["lat_deg"])
    plane = jaia_aie.TangentPlane(fixes["lat_deg"].iloc[0], fixes["lon_deg"].iloc[0])
    north, east = plane.forward(fixes["lat_deg"], fixes["lon_deg"])
    for column, values in (("north_meas_m", north), ("east_meas_m", east)):
        got = jaia_aie.resample(fixes["time_s"], values, grid, max_gap_s=summary["config"][
            "max_gap_s"])
        np.testing.assert_array_equal(got, estimates[column].to_numpy())
    lat, lon = plane.reverse(jaia_aie.resample(fixes["time_s"], north, grid),
                             jaia_aie.resample(fixes["time_s"], east, grid))
    np.testing.assert_array_equal(lat, estimates["lat_meas_deg"].to_numpy())
    np.testing.assert_array_equal(lon, estimates["lon_meas_deg"].to_numpy())
    heading = jaia_aie.resample(log["time_s"], log["heading_deg"], grid, "angle_deg")
    # replay carries the heading in radians (× π/180, later × 180/π and wrapped): two roundings
    # of a value below 360°, at most an ulp of 360 each.
    turn = jaia_aie.angle_difference_deg(heading, estimates["heading_meas_deg"].to_numpy())
    assert np.abs(turn).max() <= 1.2e-13
