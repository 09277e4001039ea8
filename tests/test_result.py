"""Result (issue 2 item 5): named SI signals, DataFrame, CSV / Parquet round trip, plot."""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
import pytest

from eots import Result, simulate
from eots.config.controllers import NFTSMGains
from eots.config.plant import Axis
from eots.config.scenario import Scenario

IDEAL = ["t", "yd", "yd_rate", "yd_accel", "angle", "rate", "bristle", "voltage", "friction",
         "disturbance", "sliding", "friction_est", "zhat", "muhat", "nuhat", "deltahat",
         "integral", "error"]


@pytest.fixture(scope="module")
def result(request) -> Result:
    """0.3 s of NFTSM (docs/model.md §3 starting gains) in rig mode: every signal is non-trivial."""
    axis: Axis = request.getfixturevalue("swapped_axis").with_friction(mu=1.2, nu=0.8)
    gains = NFTSMGains(k1=10.0, k2=0.3, phi1=2.2, phi2=1.5, k3=5.0, k4=50.0,
                       estimation={"gamma": 0.01, "projection": True},
                       boundary_layer={"kind": "tanh", "width": 1e-4})
    sc = Scenario(axis=axis, controller=gains,
                  reference={"kind": "sine", "components": [{"amplitude": math.radians(1.0),
                                                             "frequency": 0.3}]},
                  disturbance={"constant": 0.5}, rig={"mode": "rig", "drive_limit": 24.0},
                  duration=0.3, solver={"step": 2.5e-4, "log_period": 1e-3})
    return simulate(sc)


def test_signals_are_named_and_si(result: Result) -> None:
    assert result.names == [*IDEAL[:10], "angle_meas", "rate_meas", *IDEAL[10:]]
    np.testing.assert_array_equal(result.error, result.angle - result.yd)
    assert result["angle"] is result.angle
    assert result.yd.max() == pytest.approx(math.radians(1.0) * math.sin(0.6 * math.pi * 0.3),
                                            rel=1e-2)  # radians, not degrees
    assert result.meta == {"step_s": 2.5e-4, "mode": "rig", "controller": "nftsm", "status": "ok"}


def test_to_frame_has_units_in_column_names(result: Result) -> None:
    frame = result.to_frame()
    assert len(frame) == len(result.t)
    assert {"t [s]", "angle [rad]", "rate [rad/s]", "voltage [V]", "friction [N*m]",
            "yd_accel [rad/s**2]", "muhat [-]"} <= set(frame.columns)
    np.testing.assert_array_equal(frame["angle [rad]"].to_numpy(), result.angle)


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_save_load_round_trip_is_exact(result: Result, tmp_path, suffix: str) -> None:
    path = result.save(tmp_path / f"run{suffix}")
    back = Result.load(path)
    assert back.names == result.names
    for name in result.names:
        np.testing.assert_array_equal(back[name], result[name], err_msg=name)
    assert back.meta == result.meta
    assert back.scenario == result.scenario
    assert back.scenario["rig"]["drive_limit"] == 24.0
    if suffix == ".csv":
        assert (tmp_path / "run.csv.json").exists()  # the scenario travels in a sidecar


def test_unknown_extension_is_refused(result: Result, tmp_path) -> None:
    with pytest.raises(ValueError, match=r"unknown extension '\.xlsx'; use \.csv or \.parquet"):
        result.save(tmp_path / "run.xlsx")
    with pytest.raises(ValueError, match="unknown extension"):
        Result.load(tmp_path / "run.txt")


def test_plot_draws_one_panel_per_signal_in_degrees(result: Result) -> None:
    fig = result.plot(("angle", "error", "voltage"))
    try:
        axes = fig.axes
        assert [ax.get_ylabel() for ax in axes] == ["angle [deg]", "error e1 = y − yd [deg]",
                                                   "drive voltage U [V]"]
        angle_line = axes[0].get_lines()[1]  # after the dashed reference
        np.testing.assert_allclose(angle_line.get_ydata(), np.degrees(result.angle))
    finally:
        plt.close(fig)
