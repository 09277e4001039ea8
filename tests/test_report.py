"""Report pieces (issue 9 items 1, 3, 4): warnings once, units, readings, figures, titles,
and no citation of a file a clone does not have."""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest

from eots.report.build import distinct_warnings
from eots.report.figures import errors_figure, paper_figure
from eots.reproduction import verdicts
from eots.reproduction.plan import SCENARIO_BY_ID
from eots.reproduction.runner import Outcome
from eots.sim.result import Result

ROOT = Path(__file__).resolve().parents[1]


def _outcome(scenario: str, warnings: list[str]) -> Outcome:
    return Outcome(scenario, "nftsm", "ok", warnings=warnings)


def test_a_warning_naming_its_scenario_is_listed_once_with_every_scenario() -> None:
    text = ("StribeckWarning: scenario '{}': stiction Fs = 1.52 N m is below Coulomb "
            "Fc = 4.78 N m")
    outcomes = [_outcome(s, [text.format(s)]) for s in ("step", "sine", "step")]
    outcomes.append(_outcome("sine", ["CoarseEncoderWarning: one count"]))
    listed = distinct_warnings(outcomes)
    assert [w["count"] for w in listed] == [1, 3]
    stribeck = listed[1]
    assert "scenario '" not in stribeck["message"] and stribeck["scenarios"] == "step, sine"


def test_every_quoted_metric_has_its_unit() -> None:
    values = {k: 1.0 for k in verdicts.METRIC_UNITS} | {"reference_amplitude_deg": 20.0}
    runs = {c: values for c in ("nftsm", "aibsm", "nftsm-nocomp", "nftsm-fixed")}
    for claim in verdicts.CLAIMS:
        scenario = claim.scenarios[0]
        check = verdicts.evaluate(claim, {scenario: runs}, {scenario: "rig"}).checks[0]
        numbers = re.findall(r"(\d(?:\.\d+)?(?:e-?\d+)?)([^\d.e]{0,3})", check.evidence)
        assert "°" in check.evidence or " s" in check.evidence or "%" in check.evidence \
            or "N m" in check.evidence, check.evidence
        assert numbers


def test_a_paper_figure_missed_on_the_better_side_is_read_as_not_a_failure() -> None:
    claim = next(c for c in verdicts.CLAIMS if c.claim_id == "step-settling")
    fast = {"nftsm": {"settling_time_s": 0.3}}
    slow = {"nftsm": {"settling_time_s": 3.0}}
    modes = {"step": "rig", "step-ideal": "ideal"}
    v = verdicts.evaluate(claim, {"step": fast, "step-ideal": fast}, modes)
    assert v.verdict == "not confirmed" and "not a failure" in v.reading
    assert "3× faster" in v.checks[0].short
    v = verdicts.evaluate(claim, {"step": slow, "step-ideal": slow}, modes)
    assert v.verdict == "not confirmed" and v.reading == "eots does worse than the paper's number"
    v = verdicts.evaluate(claim, {"step": {"nftsm": {"settling_time_s": 1.0}},
                                  "step-ideal": fast}, modes)
    assert v.verdict.startswith("depends") and "not a failure" in v.reading


def _result(scale: float, n: int = 3000) -> Result:
    t = np.arange(n) * 1e-3
    yd = np.full(n, np.radians(20.0))
    signals = {"t": t, "yd": yd, "angle": yd - scale * np.exp(-t), "rate": np.zeros(n),
               "voltage": np.sin(300 * t) * scale, "friction": np.full(n, 5.0),
               "friction_est": np.full(n, 5.0) + scale}
    return Result(signals, {"name": "step"}, {"mode": "rig", "controller": "nftsm"})


def test_figures_are_titled_and_have_the_friction_error_and_ablation_panels() -> None:
    step = SCENARIO_BY_ID["step"]
    metrics = {c: {"settling_time_s": 0.3, "steady_state_error_deg": 0.01,
                   "reference_amplitude_deg": 20.0} for c in ("nftsm", "aibsm")}
    fig = paper_figure(step, "rig", {"nftsm": _result(0.1), "aibsm": _result(0.2)}, metrics)
    title = fig._suptitle.get_text()
    assert "'step'" in title and "rig" in title and "NFTSM" in title and "AIBSM" in title
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert any("hat F - F" in lab for lab in labels)
    error_axis = next(ax for ax in fig.axes if ax.get_ylabel().startswith("|e|"))
    assert error_axis.get_yscale() == "log"
    legend = [t.get_text() for t in error_axis.get_legend().get_texts()]
    assert any("encoder count" in t for t in legend) and any("2 % settling" in t for t in legend)
    plt.close(fig)
    results = {c: _result(s) for c, s in (("nftsm", 0.1), ("aibsm", 0.2), ("pid", 0.3),
                                          ("nftsm-nocomp", 1.0), ("nftsm-fixed", 0.5))}
    fig = errors_figure(step, "rig", results, metrics)
    assert len(fig.axes) == 2
    top, bottom = ([t.get_text() for t in ax.get_legend().get_texts()] for ax in fig.axes)
    assert not any("no friction" in t for t in top) and any("no friction" in t for t in bottom)
    plt.close(fig)


def test_result_plot_is_titled_with_scenario_and_controller() -> None:
    fig = _result(0.1).plot(("angle", "error"))
    assert fig._suptitle.get_text() == "scenario 'step' (rig): controller nftsm"
    plt.close(fig)


def _files() -> list[Path]:
    files = [ROOT / "README.md", *(ROOT / "docs").glob("*.md")]
    for folder in ("src", "tests", "benchmarks"):
        files += [p for p in (ROOT / folder).rglob("*") if p.suffix in (".py", ".toml", ".md")]
    return files


def test_no_file_cites_the_specification_outside_the_repository() -> None:
    cited = re.compile(r"SPEC\.md|BASELINES\.md|SPEC §|BASELINES §")
    offenders = [str(p.relative_to(ROOT)) for p in _files()
                 if p.name != "test_report.py" and cited.search(p.read_text())]
    assert offenders == []


@pytest.mark.parametrize("doc", ["model", "baselines"])
def test_every_section_citation_lands_on_a_section(doc: str) -> None:
    text = (ROOT / "docs" / f"{doc}.md").read_text()
    headings = set(re.findall(r"^#{2,3} (\d+[a-z]?(?:\.\d+)?)\.? ", text, flags=re.M))
    # "§8.6" is item 6 of the numbered list of §8
    for number, body in re.findall(r"^## (\d+)\. .*?\n(.*?)(?=^## |\Z)", text,
                                   flags=re.M | re.S):
        headings |= {f"{number}.{item}" for item in re.findall(r"^(\d+)\. ", body, flags=re.M)}
    cites = set()
    for p in _files():
        for ref in re.findall(rf"docs/{doc}\.md §([\d a-z.–-]+)", p.read_text()):
            first = re.match(r"\d+[a-z]?(?:\.\d+)?", ref)
            if first:
                cites.add(first.group(0).rstrip("."))
    assert cites and cites <= headings, cites - headings
