"""Python as its stubs and docs say (issue 27): ArrayLike means lists, Series and integer arrays;
jaia_aie.batch after a plain import; Status names its bits."""
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

import jaia_aie


def increments(n=300, seed=11):
    rng = np.random.default_rng(seed)
    y = 0.8 + 0.2 * rng.standard_normal(n)
    y[::17] = np.nan
    return y


@pytest.mark.parametrize("make", [
    lambda: jaia_aie.AdaptiveInputEstimator(channel="surge"),
    lambda: jaia_aie.KalmanFilter(channel="surge"),
    lambda: jaia_aie.AugmentedKalmanFilter(channel="surge"),
])
def test_run_takes_a_list_a_series_and_integers_as_float64(make):
    y = increments()
    reference = make().run(y)
    as_series = make().run(pd.Series(y, index=np.arange(len(y)) * 3))  # index is not used
    as_list = make().run(list(y))
    for key, value in reference.items():
        np.testing.assert_array_equal(as_series[key], value)
        np.testing.assert_array_equal(as_list[key], value)
    integers = np.round(np.nan_to_num(y) * 10).astype(np.int64)
    np.testing.assert_array_equal(make().run(integers)["output"],
                                  make().run(integers.astype(np.float64))["output"])
    strided = np.repeat(y, 2)[::2]  # not contiguous
    assert not strided.flags.c_contiguous
    np.testing.assert_array_equal(make().run(strided)["output"], reference["output"])


def test_the_kalman_filters_constant_input_stays_a_number():
    y = increments()
    kf = jaia_aie.KalmanFilter(channel="surge")
    np.testing.assert_array_equal(jaia_aie.KalmanFilter(channel="surge").run(y, np.float64(2.5))["output"],
                                  kf.run(y, [2.5] * len(y))["output"])


def test_an_array_of_the_wrong_shape_or_text_names_the_argument():
    aie = jaia_aie.AdaptiveInputEstimator(channel="surge")
    with pytest.raises(TypeError, match="measurements: expected a 1-D array"):
        aie.run(np.zeros((3, 2)))
    with pytest.raises(TypeError, match="measurements: expected a 1-D array of numbers"):
        aie.run(["a", "b"])


def test_batch_is_reachable_after_a_plain_import():
    # A fresh interpreter: nothing else has imported the submodule.
    code = "import jaia_aie; print(jaia_aie.batch.__name__)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "jaia_aie.batch"


def test_status_names_its_bits():
    bits = jaia_aie.Status(129)
    names = str(bits).split("|")
    assert len(names) == 2 and all(name.isupper() for name in names)
    assert int(bits) == 129
    assert repr(bits) == f"<Status.{bits}: 129>"
    assert str(jaia_aie.Status(0)) == "OK"
    assert jaia_aie.Status(129) & jaia_aie.Status(1)
