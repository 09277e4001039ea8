"""Software in the loop: the generated C step against ``DigitalController.update`` (issue 11).

Design: each rig scenario (sine, multisine, step: 1 kHz, 0.01° encoder, tracking-observer
rate estimate, 24 V drive, one-sample delay, noisy disturbance) is simulated once per
controller by the engine, logged once per sample. The logged measurement sequence
(``angle_meas``, ``rate_meas``, ``yd``, ``yd_rate``, ``yd_accel`` at each sample instant)
is fed both to ``DigitalController.update`` and to the compiled double-precision
``eots_<id>_step``; U and the five states are compared at every sample, and the C rate
estimator is fed the logged angles and applied voltages and compared with the logged
rate. The same sequence is what the closed loop saw: the engine's applied voltage is
the Python U one sample late. Every C file is compiled with the system compiler under
``-std=c99 -Wall -Wextra -Werror -pedantic -O2 -Wdouble-promotion -Wconversion``.

The whole module runs in about 30 s on 2 cores once the engine's kernels are in
the numba cache (18 runs of 6–60 s, ~1 s each, nine 2 s variants, two float studies);
without a C compiler it is skipped with the reason, never passed.
"""

from __future__ import annotations

import math
import shutil
import subprocess
import warnings

import numpy as np
import pytest

from eots.codegen import build, find_compiler, render, spec_from_scenario
from eots.codegen.build import STRICT_FLAGS
from eots.codegen.closed_loop import close_loop
from eots.codegen.provenance import load_with_provenance
from eots.codegen.study import precision_study
from eots.config.plant import StribeckWarning
from eots.config.rig import BackwardDifference
from eots.control.registry import codegen_ids
from eots.control.stepper import DigitalController, Reference
from eots.sim.simulate import CoarseEncoderWarning, simulate

pytestmark = pytest.mark.skipif(
    find_compiler() is None,
    reason="no C compiler ($CC, cc or gcc on PATH): the generated C cannot be compiled, "
           "so the software-in-the-loop comparison cannot run")

SCENARIOS = ("sine", "multisine", "step")
RTOL = 1e-12  # issue 11: double within 1e-12 relative ...
ATOL_V = 1e-12  # ... or 1e-12 V absolute near zero


#: --config overrides of the rate loop's gains: both filters and the friction
#: feed-forward; a P rate loop without integrators and a notch; a lag, no outer integral
RATE_LOOP_FILTERS = """[controller]
lead = { zero = "20 Hz", pole = "60 Hz" }
notch = { frequency = "70 Hz", damping = 0.7, depth = 0.1 }
friction_ff = true
"""
RATE_LOOP_P_NOTCH = """[controller]
ki_theta = 0.0
ki_rate = 0.0
notch = { frequency = "40 Hz", damping = 0.5 }
"""
RATE_LOOP_LAG = """[controller]
ki_theta = 0.0
lead = { zero = "60 Hz", pole = "30 Hz" }
"""


def _config_file(text: str | None, folder):
    """``text`` written as a --config TOML in ``folder`` (None: no file)."""
    if text is None:
        return None
    path = folder / "override.toml"
    path.write_text(text)
    return path


def _load(name: str, controller: str, rate_estimator=None, *, gains=None, config=None):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        return load_with_provenance(name, controller, rate_estimator=rate_estimator,
                                    gains=gains, config=config)


def _simulate(sc):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CoarseEncoderWarning)
        return simulate(sc)


def _build(sc, controller, prov, precision, folder):
    return build(render(spec_from_scenario(sc, controller, provenance=prov), precision), folder)


def _replay(sc, r, ctl):
    """Python and C voltages and states for every logged sample; C rate estimates."""
    py = DigitalController(sc.controller, sc.controller_model,
                           sample_period=sc.rig.sample_period, drive_limit=sc.rig.drive_limit)
    n = len(r.t)
    u_py, u_c, rate_c = np.empty(n), np.empty(n), np.empty(n)
    assert tuple(py.state_names) == tuple(ctl.state)  # the same states, in the same order
    x_py, x_c = np.empty((n, len(ctl.state))), np.empty((n, len(ctl.state)))
    ctl.reset()
    for k in range(n):
        rate_c[k] = ctl.rate_step(r.angle_meas[k], r.voltage[k - 1] if k else 0.0)
        args = (r.t[k], r.angle_meas[k], r.rate_meas[k], r.yd[k], r.yd_rate[k], r.yd_accel[k])
        u_py[k] = py.update(args[0], args[1], args[2], Reference(*args[3:]))
        u_c[k] = ctl.step(*args)
        x_py[k] = py.state_vector
        x_c[k] = ctl.state_vector
    return u_py, u_c, x_py, x_c, rate_c


@pytest.mark.parametrize("scenario", SCENARIOS)
@pytest.mark.parametrize("controller", codegen_ids())
def test_double_step_matches_digital_controller_every_sample(scenario, controller,
                                                             tmp_path) -> None:
    sc, prov = _load(scenario, controller)
    r = _simulate(sc)
    assert len(r.t) == round(sc.duration / sc.rig.sample_period)  # one row per sample
    ctl = _build(sc, controller, prov, "double", tmp_path)
    u_py, u_c, x_py, x_c, rate_c = _replay(sc, r, ctl)
    du = np.abs(u_c - u_py)
    print(f"{scenario} {controller}: {len(u_py)} samples, max |ΔU| = {du.max():.3g} V, "
          f"bit-identical in {100 * np.mean(du == 0):.1f} %, "
          f"max |Δstate| = {np.abs(x_c - x_py).max():.3g}, "
          f"max |Δrate| = {np.abs(rate_c - r.rate_meas).max():.3g} rad/s")
    assert np.all(du <= np.maximum(RTOL * np.abs(u_py), ATOL_V))
    np.testing.assert_allclose(x_c, x_py, rtol=RTOL, atol=1e-300)
    # the sequence is the closed loop's: the engine applied the Python U one sample late
    assert sc.rig.computation_delay
    np.testing.assert_allclose(r.voltage[1:], u_py[:-1], rtol=RTOL, atol=ATOL_V)
    np.testing.assert_allclose(rate_c, r.rate_meas, rtol=RTOL, atol=1e-12)
    assert np.std(u_py) > 0.1  # a run that exercises the law, not a constant


def test_backward_difference_rate_estimator_matches_engine(tmp_path) -> None:
    sc, prov = _load("step", "aibsm", BackwardDifference(window=8, cutoff=40.0))
    assert sc.rig.rate_estimator.kind == "backward-difference"
    r = _simulate(sc)
    ctl = _build(sc, "aibsm", prov, "double", tmp_path / "c")
    u_py, u_c, _, _, rate_c = _replay(sc, r, ctl)
    print(f"backward difference: max |Δrate| = {np.abs(rate_c - r.rate_meas).max():.3g} rad/s, "
          f"max |ΔU| = {np.abs(u_c - u_py).max():.3g} V")
    np.testing.assert_allclose(rate_c, r.rate_meas, rtol=RTOL, atol=1e-12)
    assert np.all(np.abs(u_c - u_py) <= np.maximum(RTOL * np.abs(u_py), ATOL_V))
    assert np.count_nonzero(r.rate_meas) > len(r.t) // 2


def test_closed_loop_harness_reproduces_the_engine(tmp_path) -> None:
    """With the double C controller and rate estimator closing the loop, the harness the
    float study uses gives the engine's trajectory: the study compares precision only."""
    sc, prov = _load("step", "nftsm")
    r = _simulate(sc)
    run = close_loop(sc, _build(sc, "nftsm", prov, "double", tmp_path))
    assert run.diverged_at is None
    np.testing.assert_allclose(run.angle, r.angle, rtol=RTOL, atol=1e-15)
    np.testing.assert_allclose(run.voltage, r.voltage, rtol=RTOL, atol=ATOL_V)


@pytest.mark.parametrize(("controller", "config"), [("nftsm", None),
                                                  ("rate-loop", RATE_LOOP_FILTERS)])
def test_float_study_reports_a_closed_loop_that_tracks(controller, config, tmp_path) -> None:
    sc, prov = _load("step", controller, config=_config_file(config, tmp_path))
    spec = spec_from_scenario(sc, controller, provenance=prov)
    result = precision_study(sc, spec, tmp_path)
    print(result)
    assert result.float_diverged_at is None
    # float rounding of a ±24 V law: small against the drive, not zero
    assert 0.0 < result.replay_max_du < 0.5
    assert math.isfinite(result.change("rms")) and math.isfinite(result.change("steady_rms"))
    assert result.single.max == pytest.approx(result.double.max, rel=0.01)  # the 20° step
    assert result.single.steady_rms < 0.05  # settled within a few encoder counts (0.01°)
    assert len(result.perturbed) == 3
    notes = "\n".join(result.header_notes())
    assert "closed loop on the rig plant" in notes
    assert ("WARNING" in notes) == (abs(result.change("rms")) > 0.10
                                    or abs(result.change("steady_rms")) > 0.10)
    header = render(spec, "float", notes=result.header_notes()).header
    comment = " ".join(header.replace("\n * ", " ").split())  # the notes are wrapped
    assert all(" ".join(note.split()) in comment for note in result.header_notes())


@pytest.mark.parametrize(("controller", "config"), [("aibsm", None),
                                                  ("rate-loop", RATE_LOOP_FILTERS)])
@pytest.mark.parametrize("precision", ["double", "float"])
def test_no_global_state_and_only_math_and_stdint(controller, config, precision,
                                                  tmp_path) -> None:
    sc, prov = _load("sine", controller, config=_config_file(config, tmp_path))
    code = render(spec_from_scenario(sc, controller, provenance=prov), precision)
    includes = {line for line in (code.header + code.source).splitlines()
                if line.startswith("#include")}
    assert includes == {"#include <math.h>", "#include <stdint.h>",
                        f'#include "{code.header_name}"'}
    for word in ("malloc", "calloc", "realloc", "free(", "printf", "static double ",
                 "static float "):
        if word.startswith("static"):
            # file-scope statics are functions only: "static <type> name(" per line
            assert all("(" in ln for ln in code.source.splitlines() if ln.startswith(word))
        else:
            assert word not in code.source
    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("nm not found: cannot list the object's data symbols")
    (tmp_path / code.header_name).write_text(code.header)
    (tmp_path / code.source_name).write_text(code.source)
    obj = tmp_path / "step.o"
    subprocess.run([find_compiler(), *STRICT_FLAGS, "-c", code.source_name, "-o", str(obj)],
                   cwd=tmp_path, check=True)
    symbols = subprocess.run([nm, str(obj)], capture_output=True, text=True, check=True).stdout
    kinds = {line.split()[-2] for line in symbols.splitlines() if len(line.split()) >= 2}
    assert not kinds & set("BbDdCGgSs"), symbols  # no data or bss: no mutable globals


def _variant(name: str, folder):
    """Configurations beyond the rig presets: the paper's sgn law without projection (a
    full-drive limit cycle on the rig: saturation and anti-windup at work), a sat boundary
    layer, AIBSM without compensation, PID without integrator, the ESO without model; the
    rate loop with lead, notch and friction feed-forward, P-only with a notch, with a lag
    (--config files; the step saturates the drive at its start)."""
    from eots.config.controllers import BoundaryLayer
    from eots.config.rig import TrackingObserver

    controller, gains, config = {
        "paper-nftsm": ("nftsm", "paper", None), "paper-aibsm": ("aibsm", "paper", None),
        "paper-pid": ("pid", "paper", None), "sat-nftsm": ("nftsm", None, None),
        "sat-aibsm-nocomp": ("aibsm", None, None), "pd": ("pid", None, None),
        "rate-loop-filters": ("rate-loop", None, RATE_LOOP_FILTERS),
        "rate-loop-p-notch": ("rate-loop", None, RATE_LOOP_P_NOTCH),
        "rate-loop-lag": ("rate-loop", None, RATE_LOOP_LAG)}[name]
    sc, _ = _load("step", controller, gains=gains, config=_config_file(config, folder))
    g = sc.controller
    if name.startswith("sat"):
        est = g.estimation.model_copy(update={"compensation": "nocomp" not in name})
        g = g.model_copy(update={"boundary_layer": BoundaryLayer(kind="sat", width=1e-4),
                                 "estimation": est})
    if name == "pd":
        g = g.model_copy(update={"ki": 0.0})
    rig = sc.rig.model_copy(update={"rate_estimator": TrackingObserver(bandwidth=25.0,
                                                                       use_model=False)}) \
        if name == "pd" else sc.rig
    return controller, sc.with_(controller=g, rig=rig, duration=2.0)


@pytest.mark.parametrize("name", ["paper-nftsm", "paper-aibsm", "paper-pid", "sat-nftsm",
                                  "sat-aibsm-nocomp", "pd", "rate-loop-filters",
                                  "rate-loop-p-notch", "rate-loop-lag"])
def test_other_configurations_match_every_sample(name, tmp_path) -> None:
    controller, sc = _variant(name, tmp_path)
    r = _simulate(sc)
    ctl = build(render(spec_from_scenario(sc, controller), "double"), tmp_path)
    u_py, u_c, x_py, x_c, rate_c = _replay(sc, r, ctl)
    saturated = np.mean(np.abs(u_py) >= sc.rig.drive_limit)
    print(f"{name}: max |ΔU| = {np.abs(u_c - u_py).max():.3g} V, saturated "
          f"{100 * saturated:.0f} % of samples")
    assert np.all(np.abs(u_c - u_py) <= np.maximum(RTOL * np.abs(u_py), ATOL_V))
    np.testing.assert_allclose(x_c, x_py, rtol=RTOL, atol=1e-300)
    np.testing.assert_allclose(rate_c, r.rate_meas, rtol=RTOL, atol=1e-12)
