"""The commands as functions give the command's results to the last bit on the shipped logs."""
import json

import numpy as np
import pandas as pd
import pytest

import jaia_aie
from jaia_aie._csv import read_csv_exact
from conftest import DATA, REPLAY_LOGS, assert_bitwise_equal, read_estimates


@pytest.mark.parametrize("name", REPLAY_LOGS)
def test_replay_equals_the_command(name, cli_replays):
    expected, expected_summary = cli_replays[name]
    estimates, summary = jaia_aie.replay(DATA / name, warnings=False)
    assert_bitwise_equal(estimates, expected)
    # Everything summary.json holds but what describes its files, which an in-memory replay has
    # none of: the output paths, the file set's sizes and checksums, and the cells the CSV writer
    # left empty (the DataFrame holds those values as they are).
    for key in ("outputs", "files", "non_finite_cells"):
        del expected_summary[key]
    assert summary == expected_summary  # its warnings too, as replay warned after the run


def test_replay_keeps_the_navigation_warnings(capfd):
    """In memory as in the command: the navigation filter's warnings are in the summary's
    `warnings` and on stderr (exact fixes where an M8's 1.49 m is assumed: the GPS mean NIS is
    far below its bound)."""
    frame = pd.read_csv(DATA / "lake_turns.csv")
    fixes = frame["lat_deg"].notna()
    frame.loc[fixes, ["lat_deg", "lon_deg"]] = frame.loc[fixes, ["true_lat_deg", "true_lon_deg"]].values
    _, summary = jaia_aie.replay(frame)
    assert any(w.startswith("navigation gps: mean NIS") for w in summary["warnings"])
    assert "navigation gps: mean NIS" in capfd.readouterr().err
    _, quiet = jaia_aie.replay(frame, warnings=False)
    assert quiet["warnings"] == summary["warnings"] and capfd.readouterr().err == ""


def test_replay_columns_come_from_the_column_table(cli_replays):
    estimates, summary = jaia_aie.replay(DATA / "straight_run.csv", warnings=False)
    assert list(estimates.columns) == jaia_aie.estimates_columns()
    assert list(estimates.columns) == [c["name"] for c in summary["estimates_columns"]]
    assert estimates["k"].dtype == np.int64 and estimates["status_surge_aie"].dtype == np.int64


def test_replay_with_trace_and_config_equals_the_command(cli, tmp_path):
    config = {"step_s": 0.5, "surge": {"measurement": "sog", "aie": {"ne": 2, "nf": 5}}}
    path = tmp_path / "config.json"
    path.write_text(json.dumps(config))
    cli("replay", DATA / "lake_turns.csv", "-c", path, "-o", tmp_path / "out", "--trace", "-q")
    estimates, summary = jaia_aie.replay(DATA / "lake_turns.csv", config, trace=True,
                                         warnings=False)
    assert_bitwise_equal(estimates, read_estimates(tmp_path / "out" / "estimates.csv"))
    assert "theta_surge_4" in estimates.columns and "theta_surge_5" not in estimates.columns
    expected = json.loads((tmp_path / "out" / "summary.json").read_text())
    for key in ("outputs", "files", "non_finite_cells"):
        del expected[key]
    # Where the configuration came from: the command's -c file, Python's dict.
    assert expected.pop("config_files") == [str(path)]
    assert summary.pop("config_files") == ["<config>"]
    assert summary == expected


def test_replay_of_a_dataframe_equals_the_replay_of_its_file():
    log = read_csv_exact(DATA / "straight_run.csv")
    from_frame, summary = jaia_aie.replay(log, warnings=False)
    from_file, _ = jaia_aie.replay(DATA / "straight_run.csv", warnings=False)
    assert_bitwise_equal(from_frame, from_file)
    assert summary["input"]["file"] == "<DataFrame>"


@pytest.mark.parametrize("compare", [False, True])
def test_evaluate_equals_the_command(cli, compare):
    flags = ["--compare-measurements"] if compare else []
    expected = json.loads(cli("evaluate", DATA / "lake_turns.csv", "--json", "-q", *flags).stdout)
    result = jaia_aie.evaluate(DATA / "lake_turns.csv", compare_measurements=compare,
                               warnings=False)
    assert isinstance(result.pop("table"), str)
    assert result == expected


@pytest.mark.parametrize("withhold, flags", [(True, []), ((5, 30), ["--withhold-blocks", "5,30"])])
def test_evaluate_withheld_equals_the_command(cli, withhold, flags):
    expected = json.loads(cli("evaluate", DATA / "lake_turns.csv", "--withhold", *flags, "--json",
                              "-q").stdout)
    result = jaia_aie.evaluate(DATA / "lake_turns.csv", withhold=withhold, warnings=False)
    assert result.pop("table").startswith("withheld GPS fixes: ")
    assert result == expected
    assert result["withheld"]["block_s"] == (withhold[0] if withhold is not True else 10)


def test_identify_step_and_ramp_equal_the_command(cli, tmp_path):
    step = jaia_aie.identify_step(DATA / "tank_step.csv")
    expected = json.loads(cli("identify", "step", DATA / "tank_step.csv", "--json").stdout)
    assert step.pop("model_fragment") == step_model(cli, tmp_path, "step")
    assert step == expected
    ramp = jaia_aie.identify_ramp(DATA / "yaw_ramp.csv", loss="huber")
    expected = json.loads(
        cli("identify", "ramp", DATA / "yaw_ramp.csv", "--json", "--loss", "huber").stdout)
    ramp.pop("model_fragment")
    assert ramp == expected


def test_identify_warns_as_the_command(cli, capsys):
    """A ramp fitted with the input's sign turned: b < 0, warned of on stderr as the command
    warns, and in the report either way."""
    ramp = jaia_aie.identify_ramp(DATA / "yaw_ramp.csv", input=-1)
    done = cli("identify", "ramp", DATA / "yaw_ramp.csv", "--input", "-1", "--json")
    assert len(ramp["warnings"]) == 1 and ramp["warnings"][0].startswith("b = -")
    assert ramp["warnings"] == json.loads(done.stdout)["warnings"]
    assert done.stderr.startswith("jaia-aie: warning: b = -")
    assert capsys.readouterr().err == done.stderr
    quiet = jaia_aie.identify_ramp(DATA / "yaw_ramp.csv", input=-1, warnings=False)
    assert quiet["warnings"] == ramp["warnings"] and capsys.readouterr().err == ""
    assert jaia_aie.identify_ramp(DATA / "yaw_ramp.csv")["warnings"] == []


def test_evaluate_warns_as_the_command(cli, tmp_path, capfd):
    """A GPS σ 13× the simulator's: the GPS's mean NIS far below χ²'s band, warned of by
    evaluate (both modes) on stderr as the command warns, and in the JSON either way."""
    wide = tmp_path / "wide.json"
    wide.write_text('{"navigation": {"gps_sd_m": 20}}')
    for withhold in (None, True):
        result = jaia_aie.evaluate(DATA / "lake_turns.csv", wide, withhold=withhold)
        args = ["--withhold"] if withhold else []
        done = cli("evaluate", DATA / "lake_turns.csv", "-c", wide, "--json", *args)
        assert any(w.startswith("navigation gps: mean NIS") for w in result["warnings"])
        assert result["warnings"] == json.loads(done.stdout)["warnings"]
        assert done.stderr.startswith("jaia-aie: warning: navigation gps: mean NIS")
        assert capfd.readouterr().err == done.stderr
        quiet = jaia_aie.evaluate(DATA / "lake_turns.csv", wide, withhold=withhold,
                                  warnings=False)
        assert quiet["warnings"] == result["warnings"] and capfd.readouterr().err == ""
    assert jaia_aie.evaluate(DATA / "lake_turns.csv", warnings=False)["warnings"] == []


def step_model(cli, tmp_path, mode):
    out = tmp_path / f"{mode}.json"
    cli("identify", mode, DATA / "tank_step.csv", "-o", out)
    return json.loads(out.read_text())


def test_identify_of_a_dataframe_equals_the_file():
    frame = read_csv_exact(DATA / "tank_step.csv")
    from_frame = jaia_aie.identify_step(frame)
    from_file = jaia_aie.identify_step(DATA / "tank_step.csv")
    assert from_frame.pop("data") == "<DataFrame>"
    assert from_file.pop("data") == str(DATA / "tank_step.csv")
    assert from_frame == from_file


def test_simulate_equals_the_command(cli, tmp_path):
    out = tmp_path / "sim.csv"
    cli("simulate", "--mission", "zigzag", "--seed", "7", "--duration", "60", "-o", out)
    text = jaia_aie.simulate(mission="zigzag", seed=7, duration_s=60, as_text=True)
    assert text == out.read_text()
    frame = jaia_aie.simulate(mission="zigzag", seed=7, duration_s=60)
    assert_bitwise_equal(frame, read_estimates(out))


def test_the_log_likelihood_is_the_innovations_density(cli, tmp_path):
    """summary.json's per-sensor log-likelihood is Σ log N(ν; 0, S) over the innovations: for the
    compass (one degree of freedom) recomputed here from navigation_samples.csv's NIS and
    innovation σ, every reading but the first (which re-initialises the heading from a guess)."""
    out = tmp_path / "lake"
    cli("replay", DATA / "lake_turns.csv", "-o", out, "--every-sample", "-q")
    heading = json.loads((out / "summary.json").read_text())["navigation"]["sensors"]["heading"]
    samples = pd.read_csv(out / "navigation_samples.csv")
    formed = samples["nis_heading"].notna()
    nis = samples.loc[formed, "nis_heading"].to_numpy()[1:]
    sd = np.radians(samples.loc[formed, "sd_innovation_heading_deg"].to_numpy()[1:])
    density = -0.5 * (nis + np.log(sd ** 2) + np.log(2 * np.pi))
    assert heading["log_likelihood_terms"] == len(density) > 1000
    # The CSV prints every value to the last bit, so only the summation order differs.
    assert heading["log_likelihood"] == pytest.approx(density.sum(), rel=1e-12)


def test_withheld_evaluation_gives_the_log_likelihood_without_the_hidden_fixes(cli, tmp_path):
    """`evaluate --withhold`'s log-likelihood is summary.json's with the hidden fixes out: the
    same innovations but for one per hidden fix that the filter's run covers (every other sample
    is fused the same): at least the scored ones, at most all of them."""
    cli("replay", DATA / "lake_turns.csv", "-o", tmp_path / "all", "-q")
    whole = json.loads((tmp_path / "all" / "summary.json").read_text())["navigation"]
    done = cli("evaluate", DATA / "lake_turns.csv", "--withhold", "--json", "-q")
    withheld = json.loads(done.stdout)
    hidden, scored = withheld["withheld"]["fixes"], withheld["withheld"]["scored"]
    assert scored > 0
    fewer = whole["log_likelihood"]["terms"] - withheld["log_likelihood"]["terms"]
    assert scored <= fewer <= hidden
