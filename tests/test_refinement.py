"""``[solver.refine]``: substeps where the velocity error is near zero (docs/numerics.md
"NFTSM ideal: refinement at e2 = 0").

The refined ideal NFTSM loop converges to a fine fixed-step reference where the plain
step does not; without the option the engine is the fixed-step engine of before, bit for
bit; bad values are refused in one line naming the field.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from eots import load_scenario, simulate
from eots.config.controllers import NFTSMGains
from eots.config.plant import StribeckWarning
from eots.config.presets import ConfigError
from eots.config.rig import Refinement
from eots.sim.packing import pack_steps

# the docs/model.md §3 starting gains (benchmarks/bench_engine.py SPEC_NFTSM)
SPEC_NFTSM = NFTSMGains(k1=10.0, k2=0.3, phi1=2.2, phi2=1.5, k3=5.0, k4=50.0,
                        estimation={"gamma": 1.0, "eta1": 1000.0, "eta2": 100.0, "eta3": 100.0},
                        boundary_layer={"kind": "tanh", "width": 1e-4})
REFINE = {"rate_error_below": "3e-9 rad/s", "substeps": 4}


def sim_sine(duration: float, step: float, refine: dict | None = None):
    """sim-sine with the SPEC gains, logged every 1 ms."""
    solver = {"step": step, "log_period": 1e-3} | ({"refine": refine} if refine else {})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        base = load_scenario("sim-sine")
    return base.with_(controller=SPEC_NFTSM, controller_id="", duration=duration,
                      solver=solver)


def rms(a, b) -> float:
    return float(np.sqrt(np.mean((a - b) ** 2)))


def test_refined_run_converges_to_the_fine_reference() -> None:
    """5 s, three velocity reversals: h = 1e-4 s refined is within 1e-6 rad RMS of
    h = 1e-5 s (measured 6.6e-7), the plain h = 1e-4 s is not (measured 2.3e-6)."""
    reference = simulate(sim_sine(5.0, 1e-5)).angle
    plain = simulate(sim_sine(5.0, 1e-4)).angle
    refined = simulate(sim_sine(5.0, 1e-4, REFINE)).angle
    assert rms(refined, reference) <= 1e-6
    assert rms(plain, reference) >= 2 * rms(refined, reference)


# the engine before [solver.refine] (main at 276e8c2): 2 s of sim-sine, h = 1e-4 s, the
# angle and rate at these logged rows (1 ms apart), bit for bit
ROWS = [0, 250, 500, 820, 830, 840, 1000, 1500, 2000]
ANGLE_BEFORE = ["0x0.0p+0", "0x1.02eb6e949e1ecp-7", "0x1.cdf5509f96cfep-7",
                "0x1.1da7cca6d953bp-6", "0x1.1dd9b0a2a820fp-6", "0x1.1de498c97258ap-6",
                "0x1.100bb134ec71fp-6", "0x1.61e880624c179p-8", "-0x1.4fef40e9944e8p-7"]
RATE_BEFORE = ["0x0.0p+0", "0x1.e03db0a9985b6p-6", "0x1.3cd21517bf724p-6",
               "0x1.adc9004dd3cdfp-10", "0x1.781a9815ce2cep-11", "-0x1.7034df280cac2p-13",
               "-0x1.4c90cecc91df6p-7", "-0x1.00506094952d0p-5", "-0x1.b411ceafbe03cp-6"]


def test_without_the_option_the_fixed_step_run_is_unchanged() -> None:
    """No ``refine``: the values of the engine before the option, exactly; and a
    threshold no step meets gives the same arrays bit for bit."""
    off = simulate(sim_sine(2.0, 1e-4))
    assert [float(off.angle[i]).hex() for i in ROWS] == ANGLE_BEFORE
    assert [float(off.rate[i]).hex() for i in ROWS] == RATE_BEFORE
    never = simulate(sim_sine(2.0, 1e-4, {"rate_error_below": "1e-300 rad/s", "substeps": 8}))
    for name in ("angle", "rate", "bristle", "voltage", "sliding"):
        np.testing.assert_array_equal(getattr(never, name), getattr(off, name))


def test_pack_steps_defaults_to_no_refinement() -> None:
    steps = pack_steps(1e-4, 10, 1, 50.0)
    assert (steps.refine_below, steps.refine_substeps, int(steps.refined[0])) == (0.0, 1, 0)
    steps = pack_steps(1e-4, 10, 1, 50.0, Refinement(rate_error_below=2e-9, substeps=5))
    assert (steps.refine_below, steps.refine_substeps) == (2e-9, 5)


def load_with(refine, scenario: str = "sim-sine"):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_scenario(scenario, overrides={"solver": {"refine": refine}})


@pytest.mark.parametrize(("refine", "message"), [
    ({"rate_error_below": "1e-8 rad/s", "substeps": 1},
     r"solver\.refine\.substeps: Input should be greater than or equal to 2 \(got 1\)"),
    ({"rate_error_below": "1e-8 rad/s", "substeps": 2.5},
     r"solver\.refine\.substeps: Input should be a valid integer, got a number with a "
     r"fractional part \(got 2\.5\)"),
    ({"rate_error_below": "1e-8 rad/s", "substeps": True},
     r"solver\.refine\.substeps: expected a whole number of substeps \(2 … 1000\), got "
     r"the boolean true"),
    ({"rate_error_below": "1e-8 rad/s", "substeps": 1001},
     r"solver\.refine\.substeps: Input should be less than or equal to 1000 \(got 1001\)"),
    ({"rate_error_below": "0 rad/s", "substeps": 4},
     r"solver\.refine\.rate_error_below: Input should be greater than 0 \(got 0\.0\)"),
    ({"rate_error_below": "1e-8 m", "substeps": 4},
     r"solver\.refine\.rate_error_below: '1e-8 m' has the wrong dimension"),
    ({"substeps": 4}, r"solver\.refine\.rate_error_below: missing field"),
    ({"rate_error_below": "1e-8 rad/s", "substeps": 4, "order": 2},
     r"solver\.refine\.order: unknown key"),
])
def test_bad_refinement_is_refused_in_one_line(refine, message: str) -> None:
    with pytest.raises(ConfigError, match=message) as err:
        load_with(refine)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize(("scenario", "message"), [
    ("step", r"solver\.refine applies to rig\.mode = 'ideal' only"),
    ("track-ship", r"solver\.refine: the two-axis engine takes fixed steps only"),
])
def test_refinement_outside_the_one_axis_ideal_loop_is_refused(scenario: str,
                                                               message: str) -> None:
    with pytest.raises(ConfigError, match=message) as err:
        load_with(REFINE, scenario)
    assert "\n" not in str(err.value)


def test_the_refined_step_count_is_reported_by_simulate_and_the_batch() -> None:
    """``Result.meta["refined_steps"]``: the steps taken as substeps, the same number from
    ``simulate`` and from a traced batch run; absent without ``refine``."""
    from eots.sim.batch import simulate_batch

    scenario = sim_sine(2.0, 1e-4, REFINE)
    single = simulate(scenario).meta["refined_steps"]
    (batched,) = simulate_batch([scenario], traces=True)
    assert single > 0
    assert batched.result.meta["refined_steps"] == single
    assert "refined_steps" not in simulate(sim_sine(0.1, 1e-4)).meta
