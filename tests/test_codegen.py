"""``eots codegen`` and the C generator without compiling (issue 11 items 1, 2, 5).

The ABI text, the constants against the validated configuration they come from, C
literals, and every bad input of the command (one line, exit code 2). The compiled
comparison is in ``test_codegen_sil.py``.
"""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pytest
from typer.testing import CliRunner

from eots.cli.main import app
from eots.codegen import CodegenError, ControllerSpec, render, spec_from_scenario
from eots.codegen.build import compile_shared, find_compiler
from eots.codegen.provenance import load_with_provenance
from eots.codegen.render import c_literal
from eots.config.plant import StribeckWarning
from eots.config.presets import load_scenario, preset_root
from eots.control.registry import codegen_ids

runner = CliRunner()


def _scenario(name="sine", controller="nftsm", **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StribeckWarning)
        return load_scenario(name, controller, **kw)


def _defines(header: str) -> dict[str, str]:
    return dict(re.findall(r"#define (\w+) \(([^)]*)\)", header))


@pytest.mark.parametrize("controller", codegen_ids())
@pytest.mark.parametrize("precision", ["double", "float"])
def test_header_declares_the_exact_abi(controller, precision) -> None:
    sc = _scenario(controller=controller)
    code = render(spec_from_scenario(sc, controller), precision)
    sym = controller.replace("-", "_")
    assert (code.header_name, code.source_name) == (f"eots_{sym}.h", f"eots_{sym}.c")
    flat = " ".join(code.header.split())
    r = precision
    assert f"}} eots_{sym}_state;" in flat
    assert f"void eots_{sym}_init(eots_{sym}_state *s);" in flat
    assert (f"{r} eots_{sym}_step(eots_{sym}_state *s, {r} t, {r} angle_meas, {r} rate_meas, "
            f"{r} yd, {r} yd_rate, {r} yd_accel);") in flat
    assert (f"{r} eots_{sym}_rate_step(eots_{sym}_rate_state *r, {r} angle_meas, "
            f"{r} u_applied);") in flat
    assert "double" not in code.source if precision == "float" else "float" not in code.source


def test_constants_come_from_the_configuration_objects() -> None:
    sc = _scenario("sine", "nftsm")
    code = render(spec_from_scenario(sc, "nftsm"), "double")
    d = {k.removeprefix("EOTS_NFTSM_"): float(v) for k, v in _defines(code.header).items()}
    g, m, f = sc.controller, sc.controller_model.motor, sc.controller_model.friction
    expected = {"K1": g.k1, "K2": g.k2, "PHI1": g.phi1, "PHI2": g.phi2, "K3": g.k3,
                "K4": g.k4, "GAMMA": g.estimation.gamma, "ETA1": g.estimation.eta1,
                "BL_WIDTH": g.boundary_layer.width, "J": m.inertia, "KE": m.back_emf_constant,
                "SIGMA0": f.sigma0, "Z_BOUND": f.bristle_bound,
                "SAMPLE_PERIOD": sc.rig.sample_period, "DRIVE_LIMIT": sc.rig.drive_limit,
                "RATE_DAMPING": sc.rig.rate_estimator.damping}
    for name, value in expected.items():
        assert d[name] == value, name  # shortest round-trip literal: exact


def test_ablations_generate_only_what_they_run() -> None:
    nocomp = render(spec_from_scenario(_scenario(controller="nftsm-nocomp"), "nftsm-nocomp"))
    fixed = render(spec_from_scenario(_scenario(controller="nftsm-fixed"), "nftsm-fixed"))
    assert "SIGMA0" not in nocomp.header and "estimate(" not in nocomp.source
    assert "GAMMA" in fixed.header and "ETA1" not in fixed.header
    assert "s->muhat += " not in fixed.source and "s->muhat = clamp" in fixed.source


RATE_LOOP_FILTERS = {"lead": {"zero": "20 Hz", "pole": "60 Hz"},
                     "notch": {"frequency": "70 Hz", "damping": 0.7, "depth": 0.1},
                     "friction_ff": True}


def test_rate_loop_generates_its_constants_and_only_the_parts_it_runs() -> None:
    """Constants exactly as the gains and nominal axis give them (the decays with the
    sample period's exp); filters, feed-forward and zero-gain integrators not generated
    when off; the struct's members are the kind's states."""
    plain = render(spec_from_scenario(_scenario(controller="rate-loop"), "rate-loop"))
    d = {k.removeprefix("EOTS_RATE_LOOP_"): v for k, v in _defines(plain.header).items()}
    assert not [k for k in d if k.startswith(("LEAD", "NOTCH")) or k in ("FC", "SIGMA2",
                                                                          "FF_WIDTH")]
    for absent in ("d_lead", "d_q2", "s->notch_position +=", "tanh(", "v_lead", "v_notch"):
        assert absent not in plain.source, absent
    assert "s->angle_integral += " in plain.source and "s->rate_integral += " in plain.source
    assert plain.states == ("angle_integral", "rate_integral", "lead", "notch_position",
                            "notch_rate")
    assert all(f"double {name};" in plain.header for name in plain.states)

    sc = _scenario(controller="rate-loop", overrides={"controller": RATE_LOOP_FILTERS})
    code = render(spec_from_scenario(sc, "rate-loop"))
    d = {k.removeprefix("EOTS_RATE_LOOP_"): float(v) for k, v in _defines(code.header).items()}
    g, f, ts = sc.controller, sc.controller_model.friction, sc.rig.sample_period
    expected = {"K_THETA": g.k_theta, "KI_THETA": g.ki_theta, "KP_RATE": g.kp_rate,
                "KI_RATE": g.ki_rate, "FF_WIDTH": g.ff_width, "FC": f.coulomb,
                "SIGMA2": f.sigma2, "LEAD_ZERO": 2 * math.pi * 20.0,
                "LEAD_POLE": 2 * math.pi * 60.0, "LEAD_DECAY": math.exp(-g.lead_pole * ts),
                "NOTCH_OMEGA": 2 * math.pi * 70.0, "NOTCH_ZETA_POLE": 0.7,
                "NOTCH_ZETA_ZERO": 0.1 * 0.7,
                "NOTCH_DECAY": math.exp(-2.0 * 0.7 * g.notch_omega * ts)}
    for name, value in expected.items():
        assert d[name] == value, name
    for present in ("s->lead = EOTS_RATE_LOOP_LEAD_DECAY * s->lead", "s->notch_position += ",
                    "s->notch_rate = EOTS_RATE_LOOP_NOTCH_DECAY * q2", "tanh(omega /",
                    "(yd_accel + v_notch)"):
        assert present in code.source, present

    bare = _scenario(controller="rate-loop", overrides={"controller": {
        "ki_theta": 0.0, "ki_rate": 0.0}})
    code = render(spec_from_scenario(bare, "rate-loop"), "float")
    assert "KI_THETA" not in code.header and "KI_RATE" not in code.header
    assert "integrator_rate" not in code.source and "(void)s;" in code.source


def test_provenance_says_when_the_family_did_not_tune_the_kind() -> None:
    sc, prov = load_with_provenance("sine", "rate-loop")
    header = render(spec_from_scenario(sc, "rate-loop", provenance=prov)).header
    assert "[rate-loop] not tuned: the family's [tuning] results cover" in " ".join(
        header.replace("\n *", " ").split())


def test_provenance_names_family_tuning_version_and_commit() -> None:
    sc, prov = load_with_provenance("sine", "nftsm-fixed", command="eots codegen x")
    header = render(spec_from_scenario(sc, "nftsm-fixed", provenance=prov)).header
    assert "gains family 'tracking'" in header and "study tracking-nftsm" in header
    assert "variant of nftsm with estimation.adaptation = false" in header
    assert "axis preset 'paper-2019'" in header
    assert re.search(r"Generated by eots \S+ \(commit \S+\)", header)
    assert "eots codegen x" in header


@pytest.mark.parametrize("value", [0.0, 1.0, -0.3, 1e-6, 24.0, 1.7453292519943296e-4,
                                   27100.90370968794, 3e38, -1e-44])
def test_c_literals_round_trip(value) -> None:
    assert float(c_literal(value, "double")) == value
    text = c_literal(value, "float")
    assert text.endswith("f") and np.float32(text[:-1]) == np.float32(value)


def test_c_literals_refuse_what_the_type_cannot_hold() -> None:
    assert c_literal(8, "double") == "8u"
    assert c_literal(1e300, "double") == "1e+300"
    with pytest.raises(CodegenError, match="finite"):
        c_literal(float("inf"), "double")
    for value in (1e300, -4e38, 1e-50):
        with pytest.raises(CodegenError, match="outside the float range; use --precision"):
            c_literal(value, "float")


def test_spec_refuses_missing_sample_period_or_drive_limit() -> None:
    sc = _scenario()
    args = (sc.controller, sc.controller_model)
    with pytest.raises(CodegenError, match="drive limit missing"):
        ControllerSpec("nftsm", *args, sample_period=1e-3, drive_limit=None)
    with pytest.raises(CodegenError, match="sample period missing"):
        ControllerSpec("nftsm", *args, sample_period=None, drive_limit=24.0)
    with pytest.raises(CodegenError, match="no C generator for controller 'lqr'; valid: nftsm"):
        ControllerSpec("lqr", *args, sample_period=1e-3, drive_limit=24.0)
    with pytest.raises(CodegenError, match="'nftsm-fixed' needs nftsm gains; got gains of kind"):
        ControllerSpec("nftsm-fixed", _scenario(controller="pid").controller,
                       sc.controller_model, sample_period=1e-3, drive_limit=24.0)
    with pytest.raises(CodegenError, match=r"rig\.mode = 'ideal'"):
        spec_from_scenario(_scenario("sine-ideal"), "nftsm")


def test_compile_without_a_compiler_is_an_error_not_a_pass(monkeypatch, tmp_path) -> None:
    monkeypatch.setenv("CC", "no-such-compiler-eots")
    assert find_compiler() is None
    with pytest.raises(CodegenError, match="no C compiler"):
        compile_shared(render(spec_from_scenario(_scenario(), "nftsm")), tmp_path)


def _codegen(*args: str):
    return runner.invoke(app, ["codegen", *args])


def _one_line_error(result, *fragments: str) -> None:
    assert result.exit_code == 2, result.output
    lines = [ln for ln in result.output.splitlines() if ln.startswith("error:")]
    assert len(lines) == 1 and "Traceback" not in result.output, result.output
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


def test_cli_writes_both_files_and_checks_they_compile(tmp_path) -> None:
    out = tmp_path / "gen"
    result = _codegen("--controller", "nftsm-nocomp", "--out", str(out), "--scenario", "step")
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in out.iterdir()) == ["eots-manifest.json", "eots_nftsm_nocomp.c",
                                                     "eots_nftsm_nocomp.h"]
    header = (out / "eots_nftsm_nocomp.h").read_text()
    assert "gains family 'step'" in header and "--scenario step" in header
    if find_compiler() is not None:
        assert "compiled cleanly" in result.output


def test_cli_generates_the_rate_loop_with_filters_from_a_config_file(tmp_path) -> None:
    config = tmp_path / "filters.toml"
    config.write_text('[controller]\nlead = { zero = "20 Hz", pole = "60 Hz" }\n'
                      'notch = { frequency = "70 Hz", damping = 0.7, depth = 0.1 }\n')
    out = tmp_path / "gen"
    result = _codegen("--controller", "rate-loop", "--config", str(config), "--out", str(out))
    assert result.exit_code == 0, result.output
    header = (out / "eots_rate_loop.h").read_text()
    assert "EOTS_RATE_LOOP_NOTCH_DECAY" in header and "--config" in header
    if find_compiler() is not None:
        assert "compiled cleanly" in result.output


@pytest.mark.parametrize(("args", "fragments"), [
    (["--controller", "lqr"], ["unknown controller 'lqr'", "nftsm-fixed"]),
    (["--controller", "nftsm", "--gains", "nope"], ["unknown gains preset 'nope'", "tracking"]),
    (["--controller", "nftsm", "--precision", "half"], ["--precision 'half'", "double, float"]),
    (["--controller", "nftsm", "--rate-estimator", "kalman"],
     ["--rate-estimator 'kalman'", "tracking-observer"]),
    (["--controller", "nftsm", "--scenario", "sine-ideal"], ["rig.mode = 'ideal'"]),
    (["--controller", "nftsm", "--config", "no-such.toml"], ["no-such.toml: no such file"]),
    (["--controller", "nftsm", "--scenario", "nope"], ["unknown scenario preset 'nope'"]),
])
def test_cli_bad_input_is_one_line(args, fragments, tmp_path) -> None:
    _one_line_error(_codegen(*args, "--out", str(tmp_path / "o")), *fragments)
    assert not (tmp_path / "o").exists()


def test_cli_refuses_a_scenario_without_drive_limit(tmp_path) -> None:
    text = (preset_root() / "scenarios" / "sine.toml").read_text()
    assert 'drive_limit = "24 V"\n' in text
    scenario = tmp_path / "nolimit.toml"
    scenario.write_text(text.replace('drive_limit = "24 V"\n', ""))
    _one_line_error(_codegen("--controller", "pid", "--scenario", str(scenario), "--out",
                             str(tmp_path / "o")), "drive limit missing", "rig.drive_limit")


def test_cli_refuses_a_non_empty_folder_without_force(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("CC", "no-such-compiler-eots")  # no compile needed here
    (tmp_path / "notes.txt").write_text("keep me")
    _one_line_error(_codegen("--controller", "pid", "--out", str(tmp_path)),
                    "non-empty folder that eots did not create", "--force")
    result = _codegen("--controller", "pid", "--out", str(tmp_path), "--force")
    assert result.exit_code == 0, result.output
    assert "not test-compiled" in result.output
    assert (tmp_path / "notes.txt").read_text() == "keep me"
    assert (tmp_path / "eots_pid.c").exists()


def test_cli_float_without_compiler_says_the_study_was_not_run(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("CC", "no-such-compiler-eots")
    result = _codegen("--controller", "aibsm", "--precision", "float", "--out", str(tmp_path))
    assert result.exit_code == 0, result.output
    header = (tmp_path / "eots_aibsm.h").read_text()
    assert "study not run: no C compiler" in header
    assert _defines(header)["EOTS_AIBSM_C1"].endswith("f")
