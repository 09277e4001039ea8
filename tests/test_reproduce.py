"""`eots reproduce --quick` end to end, and the verdict logic on known inputs (issue 4)."""

from __future__ import annotations

import json
import math
import re

import pandas as pd
import pytest
from typer.testing import CliRunner

from eots.cli.main import app
from eots.report.build import headline
from eots.report.figures import errors_name, figure_name
from eots.reproduction import runner, verdicts
from eots.reproduction.collect import run_entry
from eots.reproduction.plan import CONTROLLERS, SCENARIOS
from eots.sim.simulate import SimulationDiverged

REQUIRED = ("rms_error_deg", "max_error_deg", "max_error_pct", "settling_time_s",
            "overshoot_pct", "steady_state_error_deg", "rms_control_V")
ALWAYS_NUMBERS = ("rms_error_deg", "max_error_deg", "max_error_pct", "rms_control_V")
STEP_ONLY = ("settling_time_s", "overshoot_pct", "steady_state_error_deg")
EXPECTED_MODE = {"sim-sine": "ideal", "step": "rig", "sine": "rig", "multisine": "rig",
                 "step-ideal": "ideal", "sine-ideal": "ideal", "multisine-ideal": "ideal"}


# one worker runs every test of this module, so the quick reproduction (its module
# fixture, about 25 s) is made once under `pytest -n 2 --dist loadgroup`, not once per worker
pytestmark = pytest.mark.xdist_group("reproduce")


@pytest.fixture(scope="module")
def quick_out(tmp_path_factory):
    # two workers: a cold numba cache compiles the two engine kernels in parallel
    out = tmp_path_factory.mktemp("reproduce")
    done = CliRunner().invoke(app, ["reproduce", "--quick", "--jobs", "2", "--out", str(out)])
    assert done.exit_code == 0, done.output
    return out, done.output


def _number(v) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


def test_quick_reproduce_writes_every_output(quick_out) -> None:
    out, _ = quick_out
    for name in ("metrics.json", "metrics.csv", "report.md", "report.html"):
        assert (out / name).stat().st_size > 0, name
    for s in SCENARIOS:
        for name in (figure_name(s), errors_name(s)):
            png = out / "figures" / name
            assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name


def test_metrics_json_has_the_issue_shape_and_finite_numbers(quick_out) -> None:
    out, _ = quick_out
    doc = json.loads((out / "metrics.json").read_text())
    assert set(doc["scenarios"]) == {s.id for s in SCENARIOS}
    for s in SCENARIOS:
        entry = doc["scenarios"][s.id]
        assert entry["mode"] == EXPECTED_MODE[s.id]
        assert _number(entry["reference_amplitude_deg"]) and entry["reference_amplitude_deg"] > 0
        assert set(entry["controllers"]) == set(CONTROLLERS)
        for c, m in entry["controllers"].items():
            assert set(REQUIRED) <= m.keys(), (s.id, c)
            if m["status"] != "ok":
                assert m["status"] == "diverged" and m["message"]
                continue
            for key in ALWAYS_NUMBERS:
                assert _number(m[key]), (s.id, c, key)
            for key in STEP_ONLY:
                if s.is_step:
                    assert m[key] is None or _number(m[key]), (s.id, c, key)
                else:
                    assert m[key] is None, (s.id, c, key)
    assert {c["claim_id"] for c in doc["claims"]} == {c.claim_id for c in verdicts.CLAIMS}
    assert doc["meta"]["quick"] is True


def test_csv_has_one_row_per_run_and_the_step_amplitude_is_the_travel(quick_out) -> None:
    out, _ = quick_out
    frame = pd.read_csv(out / "metrics.csv")
    assert len(frame) == len(SCENARIOS) * len(CONTROLLERS)
    assert set(frame.columns) >= {"scenario", "mode", "controller", "status", *REQUIRED}
    doc = json.loads((out / "metrics.json").read_text())
    assert doc["scenarios"]["step"]["reference_amplitude_deg"] == pytest.approx(20.0)


def test_reports_carry_verdicts_and_html_is_self_contained(quick_out) -> None:
    out, output = quick_out
    md = (out / "report.md").read_text()
    html = (out / "report.html").read_text()
    for claim in verdicts.CLAIMS:
        assert claim.claim_id in md and claim.claim_id in output
    assert "0.2789" in md and "Table 2" in md and "Quick mode" in md
    assert "NFTSM against the AIBSM baseline, every error metric" in md
    sources = re.findall(r'<img[^>]+src="([^"]+)"', html)
    assert len(sources) == 2 * len(SCENARIOS)
    assert all(s.startswith("data:image/png;base64,") for s in sources)
    assert "encoder" in html and "drive limit" in html and "true μ, ν" in html


def _runs(nftsm: float, aibsm: float | None) -> dict:
    return {"nftsm": {"rms_error_deg": nftsm, "max_error_deg": nftsm},
            "aibsm": None if aibsm is None else {"rms_error_deg": aibsm, "max_error_deg": aibsm}}


def test_verdicts_follow_the_numbers() -> None:
    claim = next(c for c in verdicts.CLAIMS if c.claim_id == "sine-better")
    modes = {"sine": "rig", "sine-ideal": "ideal"}
    assert verdicts.evaluate(claim, {"sine": _runs(1, 2), "sine-ideal": _runs(1, 2)},
                             modes).verdict == "confirmed"
    assert verdicts.evaluate(claim, {"sine": _runs(2, 1), "sine-ideal": _runs(2, 1)},
                             modes).verdict == "not confirmed"
    assert verdicts.evaluate(claim, {"sine": _runs(1, 2), "sine-ideal": _runs(2, 1)},
                             modes).verdict.startswith("depends on the loop: holds on the sampled")
    # within the 5 % margin is not "beats"
    assert verdicts.evaluate(claim, {"sine": _runs(0.97, 1), "sine-ideal": _runs(0.97, 1)},
                             modes).verdict == "not confirmed"
    # a diverged rival is beaten; evidence carries the numbers
    v = verdicts.evaluate(claim, {"sine": _runs(1, None), "sine-ideal": _runs(1, 2)}, modes)
    assert v.verdict == "confirmed" and "diverged" in v.checks[0].evidence


def test_conclude_names_the_scenarios_when_the_split_is_not_the_loop() -> None:
    checks = (verdicts.Check("sine", True, ""), verdicts.Check("step", False, ""),
              verdicts.Check("sine-ideal", True, ""))
    modes = {"sine": "rig", "step": "rig", "sine-ideal": "ideal"}
    assert verdicts.conclude(checks, modes) == (
        "depends on the scenario: holds in sine, sine-ideal; not in step")
    assert verdicts.beats(1.0, math.inf) and not verdicts.beats(math.inf, math.inf)
    assert verdicts.near(1.3, 0.9) and not verdicts.near(1.4, 0.9)


def test_a_diverged_run_is_kept_with_its_message(monkeypatch) -> None:
    def diverge(scenario):
        raise SimulationDiverged("diverged at t = 0.1 s: test", 0.1, {})

    monkeypatch.setattr(runner, "simulate", diverge)
    [outcome] = runner.run_matrix([("step", "pid")], quick=True)
    assert outcome.status == "diverged" and "t = 0.1 s" in outcome.message
    entry = run_entry(outcome)
    assert entry["status"] == "diverged" and entry["rms_error_deg"] is None


def test_headline_weighs_every_metric_of_a_scenario() -> None:
    step = {"settling_time_s": 0.3, "settling_time_001deg_s": None, "overshoot_pct": 1.0,
            "steady_state_error_deg": 0.02, "steady_state_oscillation_deg": 0.03}
    rival = {"settling_time_s": 0.4, "settling_time_001deg_s": 1.5, "overshoot_pct": 5.0,
             "steady_state_error_deg": 0.01, "steady_state_oscillation_deg": 0.02}
    metrics = {"step": {"nftsm": step, "aibsm": rival}, "sine": _runs(2, 1),
               "multisine": _runs(1, 2)}
    text = headline(metrics, {"step": "rig", "sine": "rig", "multisine": "rig"})
    assert "wins outright in 1 of 3 scenarios" in text
    assert "better on all in multisine (rig)" in text and "worse on all in sine (rig)" in text
    assert ("step (rig: better on 2 % settling, overshoot; worse on 0.01° settling, "
            "steady-state |e|, steady-state peak-to-peak)") in text


def test_report_summary_comes_first_and_matches_the_computed_verdicts(quick_out) -> None:
    out, _ = quick_out
    md = (out / "report.md").read_text()
    doc = json.loads((out / "metrics.json").read_text())
    sections = re.findall(r"^## (.+)$", md, flags=re.M)
    assert sections[0] == "Summary" and sections[-3:] == [
        "Appendix A: assumptions", "Appendix B: gains and how they were chosen",
        "Appendix C: all metrics"]
    summary = md.split("## Summary", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in summary.splitlines() if line.startswith("| ")][1:]
    assert len(rows) == len(doc["claims"])
    for row, claim in zip(rows, doc["claims"], strict=True):
        assert f"| {claim['verdict']}" in row, (row, claim["verdict"])
    assert len(summary.splitlines()) < 40


def test_report_numbers_carry_units_and_each_warning_is_listed_once(quick_out) -> None:
    out, _ = quick_out
    md = (out / "report.md").read_text()
    behind = md.split("## The numbers behind each verdict", 1)[1].split("\n## ", 1)[0]
    # a bare number before "vs", or after "paper"/"vs" at the end of a comparison
    assert not re.search(r"\d vs ", behind), re.search(r".{40}\d vs .{20}", behind)
    assert not re.search(r"(paper|vs \w+) -?[\d.]+(e-?\d+)? \(ratio", behind)
    warnings = md.split("## Warnings raised during the runs", 1)[1].split("\n## ", 1)[0]
    items = [line for line in warnings.splitlines() if line.startswith("- ")]
    assert len(items) == len(set(items))
    assert sum("StribeckWarning" in line for line in items) == 1
    assert "<details>" in (out / "report.html").read_text()


def test_out_must_be_a_directory(tmp_path) -> None:
    target = tmp_path / "a-file"
    target.write_text("")
    done = CliRunner().invoke(app, ["reproduce", "--quick", "--out", str(target)])
    assert done.exit_code == 2 and "is not a directory" in done.output
