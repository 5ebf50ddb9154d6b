"""The filter classes: C++ semantics (they reproduce the replay's columns), run() equals a loop
of step(), presets equal the default configuration, properties."""
import math

import numpy as np
import pytest

import jaia_aie
from conftest import DATA


@pytest.fixture(scope="module")
def replayed():
    return jaia_aie.replay(DATA / "lake_turns.csv", warnings=False)


def bits(a):
    return np.asarray(a, dtype=np.float64).view(np.uint64)


@pytest.mark.parametrize("channel,measured,increment", [
    ("surge", "dS_meas_m", "dS_{}_m"), ("heading", "dtheta_meas_rad", "dtheta_{}_rad")])
def test_filters_reproduce_the_replay_to_the_last_bit(replayed, channel, measured, increment):
    replayed, summary = replayed
    # The default "auto" took the log's speed over ground; a filter, which sees no log, is told.
    assert summary["config"]["surge"]["measurement"] == "auto"
    config = {"surge": {"measurement": summary["surge_measurement"]}}
    y = replayed[measured].to_numpy()
    aie = jaia_aie.AdaptiveInputEstimator(config, channel).run(y)
    assert (bits(aie["output"]) == bits(replayed[increment.format("aie")])).all()
    assert (bits(aie["input"]) == bits(replayed[f"u_{channel}_aie"])).all()
    assert (aie["status"] == replayed[f"status_{channel}_aie"].to_numpy()).all()
    kf = jaia_aie.KalmanFilter(config, channel).run(y)
    assert (bits(kf["output"]) == bits(replayed[increment.format("kf")])).all()
    aug = jaia_aie.AugmentedKalmanFilter(config, channel).run(y)
    assert (bits(aug["output"]) == bits(replayed[increment.format("augkf")])).all()
    assert (bits(aug["input"]) == bits(replayed[f"u_{channel}_augkf"])).all()


def measurements(n=2000, seed=3):
    """Noisy increments with missing samples (NaN) and a change of level."""
    rng = np.random.default_rng(seed)
    y = 1.0 + 0.3 * rng.standard_normal(n)
    y[n // 2:] += 0.5
    y[rng.random(n) < 0.05] = np.nan
    return y


def test_aie_run_equals_step_loop():
    y = measurements()
    batch = jaia_aie.AdaptiveInputEstimator().run(y, coefficients=True)
    aie = jaia_aie.AdaptiveInputEstimator()
    for k, value in enumerate(y):
        status = aie.step(value)
        assert status == batch["status"][k]
        assert aie.output == batch["output"][k] and aie.input == batch["input"][k]
        assert aie.innovation == batch["innovation"][k]
    assert (bits(aie.coefficients) == bits(batch["coefficients"][-1])).all()
    assert aie.steps == len(y)
    assert batch["coefficients"].shape == (len(y), aie.theta_size)


def test_kf_and_augkf_run_equal_step_loops():
    y = measurements(500)
    u = np.linspace(0.0, 2.0, len(y))
    kf_batch = jaia_aie.KalmanFilter(channel="heading").run(y, u)
    kf = jaia_aie.KalmanFilter(channel="heading")
    aug_batch = jaia_aie.AugmentedKalmanFilter().run(y)
    aug = jaia_aie.AugmentedKalmanFilter()
    for k in range(len(y)):
        assert kf.step(y[k], u[k]) == kf_batch["status"][k]
        assert kf.output == kf_batch["output"][k]
        assert aug.step(y[k]) == aug_batch["status"][k]
        assert aug.output == aug_batch["output"][k] and aug.input == aug_batch["input"][k]
    nominal = jaia_aie.KalmanFilter().run(y)  # the configuration's kf.nominal_input (1)
    same = jaia_aie.KalmanFilter().run(y, np.full(len(y), 1.0))
    assert (bits(nominal["output"]) == bits(same["output"])).all()


def test_presets_equal_the_default_configuration():
    y = measurements(300)
    for channel in ("surge", "heading"):
        a = jaia_aie.AdaptiveInputEstimator.preset(channel).run(y)
        b = jaia_aie.AdaptiveInputEstimator(channel=channel).run(y)
        assert (bits(a["output"]) == bits(b["output"])).all()


def test_config_changes_the_filter_and_reset_restarts():
    aie = jaia_aie.AdaptiveInputEstimator({"surge": {"aie": {"ne": 2, "nf": 3}}})
    assert (aie.ne, aie.nf, aie.theta_size) == (2, 3, 5)
    first = aie.run(measurements(50))["output"].copy()
    aie.reset()
    assert aie.steps == 0
    assert (bits(aie.run(measurements(50))["output"]) == bits(first)).all()
    assert aie.model["A"].shape == (3, 3) and aie.state.shape == (3,)


def test_status_flags_decode():
    aie = jaia_aie.AdaptiveInputEstimator()
    status = jaia_aie.Status(aie.step(math.nan))
    assert status == jaia_aie.Status.NO_MEASUREMENT


def test_navigation_run_equals_event_loop():
    rng = np.random.default_rng(5)
    n = 400
    t = np.arange(n) * 0.1
    north = np.where(np.arange(n) % 2 == 0, 1.5 * t + rng.normal(0, 1, n), np.nan)
    east = np.where(np.arange(n) % 2 == 0, 0.2 * t + rng.normal(0, 1, n), np.nan)
    heading = 0.1 + rng.normal(0, 0.02, n)
    sog = np.where(np.arange(n) % 2 == 0, 1.5 + rng.normal(0, 0.05, n), np.nan)
    nan = np.full(n, np.nan)
    args = dict(time=t, north=north, east=east, gps_variance=np.array([2.23]), heading=heading,
                heading_variance=np.array([3e-4]), sog=sog, sog_variance=np.array([0.0025]),
                cog=nan, cog_variance=np.array([0.01]), speed_input=np.array([1.0]),
                yaw_input=np.array([0.0]))
    # The kinematic variant ("none"): the speed follows the fixes alone, checked below.
    batch = jaia_aie.NavigationFilter("none").run(**args)
    nav = jaia_aie.NavigationFilter("none")
    for k in range(n):
        status = nav.set_inputs(1.0, 0.0) | nav.predict_to(t[k])
        if not math.isnan(north[k]):
            status |= nav.fuse_gps(north[k], east[k], 2.23, 2.23)
        status |= nav.fuse_heading(heading[k], 3e-4)
        if not math.isnan(sog[k]):
            status |= nav.fuse_speed_over_ground(sog[k], 0.0025)
        assert status == batch["status"][k]
        assert (bits(nav.state) == bits(batch["state"][k])).all()
    assert nav.counts("gps")["fused"] > 0
    # The simulated ground speed is |(1.5, 0.2)| = 1.51 m/s; 0.3 m/s allows for the 1 m GPS
    # noise over 40 s and the current states sharing the velocity.
    assert abs(np.hypot(*nav.ground_velocity) - 1.51) < 0.3
    assert jaia_aie.NavigationFilterWithCompassBias().STATES == 10  # one size, biases switched
    # The default input source is replay's ("none"), not the AIE-driven filter: the same run bit
    # for bit as "none", and not that of "aie" (which the held speed input of 1.0 drives).
    default = jaia_aie.NavigationFilter().run(**args)
    assert (bits(default["state"]) == bits(batch["state"])).all()
    driven = jaia_aie.NavigationFilter("aie").run(**args)
    assert not (bits(driven["state"]) == bits(batch["state"])).all()


def test_navigation_yaw_noise_schedule():
    # q_r(c) = q0 + (q1 - q0) min(1, (c / c1)^2), and before the first command yaw.process_noise
    # (compass_window 0) or, before any compass reading, compass_quiet_fraction of it; over one
    # sub-step of a random-walk yaw rate its variance grows by exactly q_r h.
    settings = {"yaw": {"process_noise": 0.1},
                "yaw_noise_schedule": {"enabled": True, "quiet_noise": 0.02, "full_noise": 0.3,
                                       "full_command": 50.0, "compass_window": 0.0}}
    h = 0.1

    def growth(command, settings=settings):
        nav = jaia_aie.NavigationFilter("none", settings)
        nav.predict_to(0.0)
        if command is not None:
            assert nav.set_yaw_command(command) == 0
        before = nav.covariance[4, 4]
        nav.predict_to(h)
        return nav.covariance[4, 4] - before

    assert abs(growth(None) - 0.1 * h) < 1e-15
    by_compass = {"yaw": {"process_noise": 0.1},
                  "yaw_noise_schedule": {"compass_window": 0.5, "compass_quiet_fraction": 0.25}}
    assert abs(growth(None, by_compass) - 0.025 * h) < 1e-15
    assert abs(growth(25.0) - (0.02 + 0.28 * 0.25) * h) < 1e-15
    assert abs(growth(-80.0) - 0.3 * h) < 1e-15
    assert jaia_aie.NavigationFilter("none", settings).set_yaw_command(math.inf) != 0
    # run() with a command column equals the event loop that gives the same commands.
    n = 50
    t = np.arange(n) * 0.2
    command = np.where(t < 2.0, np.nan, 60.0 * np.sin(0.5 * t))
    one = np.array([1.0])
    batch = jaia_aie.NavigationFilter("none", settings).run(
        time=t, north=np.zeros(n), east=np.zeros(n), gps_variance=one, heading=np.zeros(n),
        heading_variance=np.array([3e-4]), sog=np.full(n, np.nan), sog_variance=one,
        cog=np.full(n, np.nan), cog_variance=one, speed_input=np.array([0.0]),
        yaw_input=np.array([0.0]), yaw_command=command)
    nav = jaia_aie.NavigationFilter("none", settings)
    for k in range(n):
        if not math.isnan(command[k]):
            nav.set_yaw_command(command[k])
        nav.predict_to(t[k])
        nav.fuse_gps(0.0, 0.0, 1.0, 1.0)
        nav.fuse_heading(0.0, 3e-4)
        assert (bits(nav.covariance.diagonal()) == bits(batch["variance"][k])).all()


def test_navigation_speed_noise_schedule():
    # q_U = q0 + (q1 - q0) min(1, (d / d1)^2), d the throttle less its exponential mean (window),
    # at the sub-step's middle; over one sub-step of a random-walk speed its variance grows by
    # exactly q_U h.
    settings = {"speed": {"process_noise": 0.04},
                "speed_noise_schedule": {"enabled": True, "full_noise": 0.3, "full_change": 100.0,
                                         "window": 1.5}}
    h = 0.1

    def growth(step, settings=settings):
        nav = jaia_aie.NavigationFilter("none", settings)
        nav.predict_to(0.0)
        assert nav.set_speed_command(0.0) == 0
        nav.predict_to(10.0)  # the mean settles on 0
        if step is not None:
            assert nav.set_speed_command(step) == 0
        before = nav.covariance[3, 3]
        nav.predict_to(10.0 + h)
        return nav.covariance[3, 3] - before

    assert abs(growth(None) - 0.04 * h) < 1e-14
    d = 50.0 * math.exp(-0.05 / 1.5) / 100.0
    assert abs(growth(50.0) - (0.04 + 0.26 * d * d) * h) < 1e-14
    assert abs(growth(-100.0) - (0.04 + 0.26 * math.exp(-0.1 / 1.5)) * h) < 1e-14
    assert abs(growth(100.0, {**settings, "speed_noise_schedule": {"enabled": False}})
               - 0.04 * h) < 1e-14
    assert jaia_aie.NavigationFilter("none", settings).set_speed_command(math.nan) != 0
    # run() with a throttle column equals the event loop that gives the same commands.
    n = 50
    t = np.arange(n) * 0.2
    throttle = np.where(t < 4.0, 0.0, 80.0)
    one = np.array([1.0])
    batch = jaia_aie.NavigationFilter("none", settings).run(
        time=t, north=np.zeros(n), east=np.zeros(n), gps_variance=one, heading=np.zeros(n),
        heading_variance=np.array([3e-4]), sog=np.full(n, np.nan), sog_variance=one,
        cog=np.full(n, np.nan), cog_variance=one, speed_input=np.array([0.0]),
        yaw_input=np.array([0.0]), speed_command=throttle)
    nav = jaia_aie.NavigationFilter("none", settings)
    for k in range(n):
        nav.set_speed_command(throttle[k])
        nav.predict_to(t[k])
        nav.fuse_gps(0.0, 0.0, 1.0, 1.0)
        nav.fuse_heading(0.0, 3e-4)
        assert (bits(nav.covariance.diagonal()) == bits(batch["variance"][k])).all()


def test_navigation_settings_overrides_and_errors():
    nav = jaia_aie.NavigationFilter("none", {"gps": {"threshold": 9.0}, "max_substep_s": 0.1})
    assert nav.state.shape == (10,)
    with pytest.raises(ValueError, match="unknown key 'gps.thresh'"):
        jaia_aie.NavigationFilter("aie", {"gps": {"thresh": 1.0}})
    with pytest.raises(ValueError, match="max_substep_s"):
        jaia_aie.NavigationFilter("aie", {"max_substep_s": -1.0})
