"""Bad input raises jaia_aie.InputError (a ValueError) with the command's message."""
import json

import pandas as pd
import pytest

import jaia_aie
from jaia_aie._csv import read_csv_exact
from conftest import DATA


def command_error(cli, *args):
    done = cli(*args, check=False)
    assert done.returncode == 1, done.stderr
    prefix = "jaia-aie: error: "
    line = [l for l in done.stderr.splitlines() if l.startswith(prefix)][0]
    return line[len(prefix):]


def test_input_error_is_a_value_error():
    assert issubclass(jaia_aie.InputError, ValueError)


def test_bad_config_key_names_the_key_as_the_command(cli, tmp_path):
    config = {"surge": {"aie": {"ne": 12}}}
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(config))
    expected = command_error(cli, "replay", DATA / "straight_run.csv", "-c", path, "-o",
                             tmp_path / "out", "-q")
    with pytest.raises(jaia_aie.InputError) as raised:
        jaia_aie.replay(DATA / "straight_run.csv", path)
    assert str(raised.value) == expected
    with pytest.raises(jaia_aie.InputError, match="ne"):
        jaia_aie.AdaptiveInputEstimator(config)


def test_json_syntax_error_names_line_and_column(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{"step_s": 0.5,\n  "surge": }\n')
    with pytest.raises(jaia_aie.InputError, match=r"broken\.json:2:\d+: "):
        jaia_aie.Config(path)


def test_bad_log_cell_names_file_line_column_as_the_command(cli, tmp_path):
    lines = (DATA / "straight_run.csv").read_text().splitlines()
    lines[5] = lines[5].replace(",", ",x", 1)
    path = tmp_path / "bad_log.csv"
    path.write_text("\n".join(lines) + "\n")
    expected = command_error(cli, "replay", path, "-o", tmp_path / "out", "-q")
    assert f"{path}:6:" in expected
    with pytest.raises(jaia_aie.InputError) as raised:
        jaia_aie.replay(path, warnings=False)
    assert str(raised.value) == expected
    frame = pd.read_csv(path, dtype=str, keep_default_na=False)
    with pytest.raises(jaia_aie.InputError, match="<DataFrame>:6:"):
        jaia_aie.replay(frame, warnings=False)


def test_evaluate_without_truth_and_missing_file(tmp_path):
    log = read_csv_exact(DATA / "straight_run.csv")
    no_truth = log[[c for c in log.columns if not c.startswith("true_")]]
    with pytest.raises(jaia_aie.InputError, match="no ground-truth columns"):
        jaia_aie.evaluate(no_truth, warnings=False)
    with pytest.raises(jaia_aie.InputError, match="missing.csv"):
        jaia_aie.replay(tmp_path / "missing.csv")
    # Without truth the log is scored by its own hidden fixes; the options' misuses are named.
    scored = jaia_aie.evaluate(no_truth, withhold=(2, 5), warnings=False)  # a 15 s log
    assert scored["withheld"]["scored"] > 0
    with pytest.raises(jaia_aie.InputError, match="compare_measurements: not with withhold"):
        jaia_aie.evaluate(no_truth, withhold=True, compare_measurements=True, warnings=False)
    for bad in (3, "5,30", (5,), (5, "x")):
        with pytest.raises(jaia_aie.InputError, match="withhold: expected True or"):
            jaia_aie.evaluate(no_truth, withhold=bad, warnings=False)
    with pytest.raises(jaia_aie.InputError, match="expected 0 < BLOCK_S < PERIOD_S"):
        jaia_aie.evaluate(no_truth, withhold=(60, 30), warnings=False)


def test_bad_filter_settings_and_arguments():
    with pytest.raises(jaia_aie.InputError, match="V2"):
        jaia_aie.KalmanFilter({"heading": {"noise": {"V2": -1}}}, "heading")
    with pytest.raises(ValueError, match="channel"):
        jaia_aie.AugmentedKalmanFilter(None, "sway")
    with pytest.raises(TypeError):
        jaia_aie.Config(42)
    with pytest.raises(jaia_aie.InputError, match="mission"):
        jaia_aie.simulate(mission="loop")
    with pytest.raises(jaia_aie.InputError, match="loss"):
        jaia_aie.identify_step(DATA / "tank_step.csv", loss="square")


def test_config_dict_values_json_cannot_hold_name_their_key():
    import numpy as np
    # numpy numbers are numbers: the same filter as with Python's.
    as_numpy = jaia_aie.AdaptiveInputEstimator({"surge": {"aie": {"ne": np.int64(2)}}})
    assert as_numpy.ne == 2
    with pytest.raises(jaia_aie.InputError, match=r"key 'surge\.model\.a': expected a finite number"):
        jaia_aie.Config({"surge": {"model": {"a": float("nan")}}})
    with pytest.raises(jaia_aie.InputError, match=r"key 'heading\.noise\.x0\[1\]': expected a finite"):
        jaia_aie.Config({"heading": {"noise": {"x0": [0.0, np.inf, 0.0]}}})
    with pytest.raises(jaia_aie.InputError, match=r"key 'step_s': expected a number, string"):
        jaia_aie.replay(DATA / "straight_run.csv", {"step_s": object()})


def test_a_log_of_the_wrong_type_and_text_cells_with_commas_are_named():
    with pytest.raises(TypeError, match="log: expected a path .* or a pandas DataFrame, got int"):
        jaia_aie.replay(42)
    frame = read_csv_exact(DATA / "straight_run.csv")
    frame["note"] = "calm"
    frame.loc[3, "note"] = "wind, 3 kn"
    with pytest.raises(jaia_aie.InputError,
                       match=r"<DataFrame>: column 'note', row 3: text 'wind, 3 kn' holds a comma"):
        jaia_aie.replay(frame, warnings=False)
    estimates, _ = jaia_aie.replay(frame.drop(columns="note"), warnings=False)
    reference, _ = jaia_aie.replay(DATA / "straight_run.csv", warnings=False)
    assert estimates.equals(reference)
