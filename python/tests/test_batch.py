"""jaia_aie.batch on a 2-worker LocalCluster: one row per log, equal to single-log calls."""
import pandas as pd
import pytest

import jaia_aie
from jaia_aie._csv import read_csv_exact
from jaia_aie import batch
from conftest import DATA, REPLAY_LOGS

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                       dashboard_address="127.0.0.1:0")
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


def test_batch_replay_equals_single_replays(client):
    logs = [DATA / name for name in REPLAY_LOGS]
    table, estimates = batch.replay(logs, client=client, estimates=True)
    assert list(table.index) == [str(p) for p in logs]
    assert table.index.name == "log"
    for path in logs:
        frame, summary = jaia_aie.replay(path, warnings=False)
        row = table.loc[str(path)]
        assert row["grid.steps"] == summary["grid"]["steps"]
        assert row["innovation_rms.aie.surge"] == summary["innovation_rms"]["aie"]["surge"]
        assert row["truth.rmse.position_m.aie"] == summary["truth"]["rmse"]["position_m"]["aie"]
        navigation = summary["navigation"]
        assert row["navigation.log_likelihood.total"] == navigation["log_likelihood"]["total"]
        assert row["navigation.divergence.count"] == navigation["divergence"]["count"]
        assert (row["navigation.sensors.gps.mean_nis"] ==
                navigation["sensors"]["gps"]["mean_nis"])
        assert not any(c.startswith("navigation.noise") for c in table.columns)  # inputs
        pd.testing.assert_frame_equal(estimates.loc[str(path)], frame.rename_axis("row"),
                                      check_exact=True)


def test_batch_evaluate_keyed_mapping_and_recorded_errors(client, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,lat_deg\n0,x\n")
    frame = read_csv_exact(DATA / "straight_run.csv")
    logs = {"lake": DATA / "lake_turns.csv", "straight": frame, "bad": bad}
    table = batch.evaluate(logs, client=client, errors="record")
    assert list(table.index) == ["lake", "straight", "bad"]
    single = jaia_aie.evaluate(DATA / "lake_turns.csv", warnings=False)
    assert table.loc["lake", "rmse.position_m.aie"] == single["rmse"]["position_m"]["aie"]
    assert f"{bad}:1: missing required column" in table.loc["bad", "error"]
    assert pd.isna(table.loc["lake", "error"])
    with pytest.raises(jaia_aie.InputError):
        batch.evaluate({"bad": bad}, client=client)
    # Without truth: each log scored by its own withheld fixes, as jaia_aie.evaluate(withhold=).
    withheld = batch.evaluate({"lake": DATA / "lake_turns.csv"}, withhold=(5, 30), client=client)
    single = jaia_aie.evaluate(DATA / "lake_turns.csv", withhold=(5, 30), warnings=False)
    assert (withheld.loc["lake", "withheld.position_rmse_m.nav"]
            == single["withheld"]["position_rmse_m"]["nav"])
    # Each log's warnings as their count, as the replay rows' (lake_turns: none).
    assert withheld.loc["lake", "warnings"] == len(single["warnings"]) == 0
    assert table.loc["lake", "warnings"] == 0


def test_batch_tune_equals_single_tunes_and_records_errors(client):
    # A short log keeps this quick: the first 200 s of lake_turns (366 steps; tune needs 200).
    head = read_csv_exact(DATA / "lake_turns.csv").query("time_s < 200")
    logs = {"head": head, "short": DATA / "straight_run.csv"}
    table, configs = batch.tune(logs, channels="heading", client=client, configs=True,
                                errors="record")
    assert list(table.index) == ["head", "short"] and list(configs) == ["head"]
    single = jaia_aie.tune(head, channels="heading", warnings=False)
    assert configs["head"] == single["config"]
    chosen = single["channels"]["heading"]["chosen"]
    assert table.loc["head", "channels.heading.chosen.aie.Rd"] == chosen["aie"]["Rd"]
    assert table.loc["head", "channels.heading.chosen.noise.V1"] == chosen["noise"]["V1"]
    assert table.loc["head", "evaluations"] == single["evaluations"]
    assert "only 27 grid steps with a heading measurement" in table.loc["short", "error"]


def test_batch_replay_starts_its_own_local_cluster():
    table = batch.replay([DATA / "straight_run.csv"],
                         cluster_options={"n_workers": 1, "threads_per_worker": 1})
    assert table.shape[0] == 1
