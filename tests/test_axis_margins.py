"""Loop margins of the two-axis scenarios' axes (issue 21 item 7; docs/frequency.md §10),
against the loop transfer function written out by hand."""

from __future__ import annotations

import cmath
import itertools
import math

import pytest
from scipy.optimize import brentq
from typer.testing import CliRunner

import eots
from eots.cli.main import app
from eots.interop.axis_margins import axis_margins


def hand_loop(scenario, axis_name: str, rig: bool):
    """L(jω) at the drive input of the rate-loop law (docs/frequency.md §10):
    [(K_p + K_i/s)(G + (K_θ + K_iθ/s)/s) − b Ke G] e^(−sT) / (s + b Ke), b = Kt/(R J),
    G the gyro's lag on the rate (1 ideal), T half a sample plus the computation delay
    (exact here, a Padé approximant in eots)."""
    axis = {a.name: a for a in scenario.axes}[axis_name]
    g, m = axis.controller, axis.axis.motor
    b = m.torque_constant / (m.resistance * m.inertia)  # J = 1.32 about both axes at 0
    ts = scenario.rig.sample_period
    delay = ts / 2 + ts if rig else 0.0
    wg = 2 * math.pi * axis.gyro.bandwidth

    def loop(w: float) -> complex:
        s = 1j * w
        lag = 1 / (1 + s / wg) if rig else 1.0
        pi = g.kp_rate + g.ki_rate / s
        law = pi * (lag + (g.k_theta + g.ki_theta / s) / s) - b * m.back_emf_constant * lag
        return law * cmath.exp(-s * delay) / (s + b * m.back_emf_constant)

    return loop


@pytest.mark.parametrize("rig", [False, True])
def test_rate_loop_margins_match_the_hand_written_loop(rig: bool) -> None:
    sc = eots.load_scenario("stab-ship", "rate-loop")
    loop = hand_loop(sc, "elevation", rig)
    wc = brentq(lambda w: abs(loop(w)) - 1.0, 2 * math.pi * 5, 2 * math.pi * 80)
    pm = 180.0 + math.degrees(cmath.phase(loop(wc)))
    got = axis_margins(sc, "elevation", "rig" if rig else "ideal")
    assert got.closed_loop_stable is True
    assert got.crossover_hz == pytest.approx(wc / (2 * math.pi), rel=1e-4)
    assert got.phase_margin_deg == pytest.approx(pm, abs=0.05)
    if rig:  # the phase crossover above the bandwidth, and the gain margin there
        grid = [2 * math.pi * 10 ** (1 + k / 200) for k in range(300)]  # 10 Hz … 316 Hz
        w0 = next(a for a, b in itertools.pairwise(grid)
                  if loop(a).imag * loop(b).imag < 0 and loop(a).real < 0)
        wp = brentq(lambda w: loop(w).imag, w0, w0 * 10 ** (1 / 200))
        assert got.phase_crossover_hz == pytest.approx(wp / (2 * math.pi), rel=1e-3)
        assert got.gain_margin_db == pytest.approx(-20 * math.log10(abs(loop(wp))), abs=0.02)


def test_a_law_without_a_derivative_at_zero_has_no_margins() -> None:
    got = axis_margins(eots.load_scenario("stab-ship", "nftsm"), "azimuth")
    assert got.crossover_hz is None and got.phase_margin_deg is None
    assert "not differentiable at the zero state" in got.note


def test_run_margins_in_json_and_refused_on_one_axis() -> None:
    import json

    runner = CliRunner()
    done = runner.invoke(app, ["run", "stab-ship", "--controller", "rate-loop", "--json",
                               "--margins"])
    assert done.exit_code == 0, done.output
    doc = json.loads(done.stdout)
    rig = doc["loop_margins"]["elevation"]["rig"]
    assert rig["phase_margin_deg"] > 30 and rig["closed_loop_stable"] is True
    text = runner.invoke(app, ["run", "stab-ship", "--controller", "rate-loop", "--margins"])
    assert text.exit_code == 0, text.output
    assert (f"elevation rig: crossover {rig['crossover_hz']:.3g} Hz, phase margin "
            f"{rig['phase_margin_deg']:.3g}°") in text.stdout
    one = runner.invoke(app, ["run", "sine", "--margins"])
    assert one.exit_code == 2
    assert "--margins: the loop margins are a metric of two-axis runs" in one.stderr
