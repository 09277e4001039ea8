"""Disturbance torque Δ(t) (issue 2 item 3): constant, sines, seeded noise, CSV table."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from eots import simulate
from eots.config.controllers import PIDGains
from eots.config.plant import Axis
from eots.config.scenario import Scenario
from eots.config.signals import Disturbance
from eots.io.tables import TableError
from eots.sim.packing import pack_disturbance
from eots.sim.waveforms import disturbance_at


def noise(seed: int, std: float = 0.05, bandwidth: float = 5.0) -> np.ndarray:
    _, table = pack_disturbance(Disturbance(noise={"std": std, "bandwidth": bandwidth,
                                                   "seed": seed}), 20.0)
    return table


def test_noise_is_repeatable_by_seed() -> None:
    a, b, c = noise(3), noise(3), noise(4)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a[:, 1], c[:, 1])
    np.testing.assert_array_equal(a[:, 0], c[:, 0])


def test_noise_has_the_requested_std_and_band() -> None:
    """Standard deviation exact (rescaled); Welch PSD: < 1 % of the power above 3× the
    bandwidth (filtfilt of a 2nd-order Butterworth: −24 dB/octave)."""
    table = noise(7, std=0.05, bandwidth=5.0)
    t, x = table[:, 0], table[:, 1]
    assert t[-1] >= 20.0 and np.allclose(np.diff(t), t[1] - t[0])
    assert x.std() == pytest.approx(0.05, rel=1e-12)
    f, p = signal.welch(x, fs=1.0 / (t[1] - t[0]), nperseg=1024)
    assert p[f > 15.0].sum() < 0.01 * p.sum()
    assert p[f < 5.0].sum() > 0.8 * p.sum()


def test_constant_and_sines_are_summed() -> None:
    d = Disturbance(constant=0.3, sines=[{"amplitude": 0.2, "frequency": 0.5},
                                         {"amplitude": 0.1, "frequency": 3.0, "phase": 1.0}])
    dp, dt = pack_disturbance(d, 10.0)
    for t in np.linspace(0.0, 10.0, 101):
        expected = (0.3 + 0.2 * math.sin(2 * math.pi * 0.5 * t)
                    + 0.1 * math.sin(2 * math.pi * 3.0 * t + 1.0))
        assert disturbance_at(dp, dt, t) == pytest.approx(expected, abs=1e-15)
    assert d.bound == pytest.approx(0.6)


def test_csv_table_is_read_in_its_units_and_interpolated(tmp_path) -> None:
    """Time in ms, torque in mN·m; linear between rows, held beyond the last one."""
    path = tmp_path / "torque.csv"
    path.write_text("time,torque\n0,0\n500,200\n1000,-100\n")
    d = Disturbance(constant=0.05, table={"file": str(path), "time_unit": "ms",
                                          "torque_unit": "mN*m"})
    dp, dt = pack_disturbance(d, 2.0)
    np.testing.assert_allclose(dt, [[0.0, 0.0], [0.5, 0.2], [1.0, -0.1]])
    for t, expected in [(0.0, 0.0), (0.25, 0.1), (0.5, 0.2), (0.75, 0.05), (1.0, -0.1),
                        (1.7, -0.1)]:
        assert disturbance_at(dp, dt, t) == pytest.approx(0.05 + expected, abs=1e-15)


def test_noise_and_table_add_up(tmp_path) -> None:
    path = tmp_path / "torque.csv"
    path.write_text("time,torque\n0,1\n2,1\n")
    only_noise = noise(2)
    _, both = pack_disturbance(Disturbance(noise={"std": 0.05, "bandwidth": 5.0, "seed": 2},
                                           table={"file": str(path)}), 20.0)
    inside = both[:, 0] <= 2.0
    np.testing.assert_allclose(both[inside, 1],
                               np.interp(both[inside, 0], *only_noise.T) + 1.0, atol=1e-15)


def test_engine_applies_the_disturbance_it_logs(paper_axis: Axis, tmp_path) -> None:
    """The logged Δ equals Δ(t) at every log time, and it acts on the plant: with a zero
    motor torque (PID with zero gains), 0.5 N m < Fs leaves the axis in presliding
    (stationary after the first oscillation), and adding 5 N m at 0.5 s (total above
    Fc, the largest steady friction) makes it slide."""
    path = tmp_path / "torque.csv"
    path.write_text("time,torque\n0,0\n0.5,0\n0.51,-5\n1,-5\n")
    d = {"constant": -0.5, "table": {"file": str(path)}}
    r = simulate(Scenario(axis=paper_axis, controller=PIDGains(kp=0.0, ki=0.0, kd=0.0),
                          reference={"kind": "ramp", "rate": 0.0}, disturbance=d,
                          duration=1.0, solver={"step": 1e-4, "log_period": 1e-3}))
    dp, dt = pack_disturbance(Disturbance.model_validate(d), 1.0)
    np.testing.assert_array_equal(r.disturbance, [disturbance_at(dp, dt, t) for t in r.t])
    held = (r.t > 0.3) & (r.t < 0.5)
    assert np.ptp(r.angle[held]) < 1e-2 * r.angle[held].max()  # ringing decays as e^(−19 t)
    assert r.angle[held].max() < paper_axis.friction.stiction / paper_axis.friction.sigma0
    assert r.angle[-1] > 100 * r.angle[held].max()


@pytest.mark.parametrize(("text", "message"), [
    ("time,torque\n0,0\n1,x\n", r"row 3, column 'torque': 'x' is not a finite number"),
    ("time,torque\n0,0\n0,1\n", r"row 3, column 'time': values must be strictly increasing"),
    ("time,force\n0,0\n1,1\n", r"missing column\(s\) \['torque'\]"),
])
def test_bad_torque_tables_name_the_row_or_column(tmp_path, text: str, message: str) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(TableError, match=message):
        pack_disturbance(Disturbance(table={"file": str(path)}), 1.0)
