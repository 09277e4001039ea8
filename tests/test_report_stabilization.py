"""`eots report stabilization --quick` end to end (issue 8 item 5; docs/gimbal.md §7)."""

from __future__ import annotations

import json
import math
import re

import matplotlib.image
import pytest
from typer.testing import CliRunner

import eots
from eots.analysis.metrics import summary
from eots.cli.main import app
from eots.config.gimbal_scenario import GimbalScenario

SCENARIOS = ("stab-ship", "stab-vehicle", "track-ship")
CONTROLLERS = {"NFTSM": "nftsm", "AIBSM": "aibsm", "PID": "pid", "Rate loop": "rate-loop"}
QUICK_S = 10.0
PNG = b"\x89PNG\r\n\x1a\n"
#: the page's column headers and where summary() keeps each value
COLUMN_KEYS = {
    "10 ms jitter el [µrad]": ("jitter_urad", "exposure", "10 ms", "el"),
    "10 ms jitter xel [µrad]": ("jitter_urad", "exposure", "10 ms", "xel"),
    "33 ms jitter el [µrad]": ("jitter_urad", "exposure", "33 ms", "el"),
    "33 ms jitter xel [µrad]": ("jitter_urad", "exposure", "33 ms", "xel"),
    "jitter >1 Hz total [µrad]": ("jitter_urad", "total"),
    "drift <1 Hz total [µrad]": ("drift_urad", "total"),
    "RMS total [µrad]": ("los_rms_urad", "total"), "peak total [µrad]": ("los_peak_urad", "total"),
    "isolation el [dB]": ("isolation_db", "el"), "isolation xel [dB]": ("isolation_db", "xel"),
    "axis error az RMS [µrad]": ("rms_error_urad_az",),
    "axis error el RMS [µrad]": ("rms_error_urad_el",),
    "RMS U az [V]": ("rms_control_V_az",), "RMS U el [V]": ("rms_control_V_el",),
}
#: a cell printed to 4 significant digits is within half a unit of the 4th digit
CELL_REL = 5e-4
#: the budget's cells have 3 significant digits
BUDGET_CELL_REL = 5e-3


# one worker runs every test of this module, so the quick stabilization page (its module
# fixture, about 30 s) is made once under `pytest -n 2 --dist loadgroup`, not once per worker
pytestmark = pytest.mark.xdist_group("stabilization")


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    out = tmp_path_factory.mktemp("stabilization")
    done = CliRunner().invoke(app, ["report", "stabilization", "--quick", "--jobs", "2",
                                    "--out", str(out)])
    assert done.exit_code == 0, done.output
    return out


@pytest.fixture(scope="module")
def reference_metrics():
    """summary() of the same quick runs, simulated here in this process."""
    metrics = {}
    for sid in SCENARIOS:
        for ctl in CONTROLLERS.values():
            sc = eots.load_scenario(sid, ctl)
            sc = GimbalScenario.model_validate(sc.model_dump()
                                               | {"duration": min(sc.duration, QUICK_S)})
            metrics[sid, ctl] = summary(eots.simulate(sc))
    return metrics


def _at(metrics: dict, path: tuple[str, ...]):
    for key in path:
        metrics = metrics[key]
    return metrics


def _tables(md: str) -> dict[str, list[dict[str, str]]]:
    """Scenario -> rows of its results table (header -> cell), from the Markdown."""
    tables = {}
    for section in re.split(r"^## ", md, flags=re.M)[1:]:
        sid = section.split(":", 1)[0]
        section = section.split("\n### ", 1)[0]  # the results table, not the later ones
        lines = [ln for ln in section.splitlines() if ln.startswith("| controller |")
                 or ln.startswith(tuple(f"| {label} |" for label in CONTROLLERS))]
        header = [c.strip() for c in lines[0].strip("|").split("|")]
        tables[sid] = [dict(zip(header, (c.strip() for c in ln.strip("|").split("|")),
                                strict=True)) for ln in lines[1:]]
    return tables


def test_writes_the_page_and_a_complete_manifest(page) -> None:
    for name in ("stabilization.md", "stabilization.html", "stabilization.json"):
        assert (page / name).stat().st_size > 0
    manifest = json.loads((page / "eots-manifest.json").read_text())
    assert manifest["complete"] is True
    assert manifest["command"] == "eots report stabilization --quick"
    figures = sorted(p.relative_to(page).as_posix() for p in (page / "figures").iterdir())
    assert figures == sorted(f"figures/{s}-{kind}.png" for s in SCENARIOS
                             for kind in ("los", "psd", "rate", "rejection"))
    assert set(figures) <= set(manifest["files"])


def test_every_figure_is_a_png_linked_and_embedded(page) -> None:
    md = (page / "stabilization.md").read_text()
    html = (page / "stabilization.html").read_text()
    figures = sorted((page / "figures").iterdir())
    for path in figures:
        assert path.read_bytes()[:8] == PNG, path
        height, width = matplotlib.image.imread(path).shape[:2]
        assert width > 500 and height > 300, path
        assert f"]({path.relative_to(page).as_posix()})" in md
    assert html.count('src="data:image/png;base64,') == len(figures)


def test_table_numbers_equal_summary_of_the_same_runs(page, reference_metrics) -> None:
    tables = _tables((page / "stabilization.md").read_text())
    assert set(tables) == set(SCENARIOS)
    data = json.loads((page / "stabilization.json").read_text())["scenarios"]
    for sid, rows in tables.items():
        assert [r["controller"] for r in rows] == list(CONTROLLERS)
        for row in rows:
            ctl = CONTROLLERS[row["controller"]]
            expected = reference_metrics[sid, ctl]
            run = data[sid]["runs"][ctl]
            assert run["status"] == "ok"
            for header, path in COLUMN_KEYS.items():
                want, got = _at(expected, path), _at(run["metrics"], path)
                if want is None:
                    assert got is None and row[header] == "—", (sid, ctl, header)
                else:  # the same seeded run, here and in a worker process
                    assert got == pytest.approx(want, rel=1e-12), (sid, ctl, header)
                    assert float(row[header]) == pytest.approx(want, rel=CELL_REL), \
                        (sid, ctl, header)


def test_isolation_defined_on_the_vehicle_explained_on_the_short_ship_runs(
        reference_metrics) -> None:
    # 10 s is shorter than one period of the ship's 0.07 Hz yaw: no isolation, a reason
    ship = reference_metrics["stab-ship", "aibsm"]
    assert ship["isolation_db"] == {"el": None, "xel": None}
    assert "shorter than one period" in ship["isolation_note"]["el"]
    vehicle = reference_metrics["stab-vehicle", "aibsm"]
    assert all(math.isfinite(vehicle["isolation_db"][a]) for a in ("el", "xel"))


def test_findings_follow_the_numbers(page, reference_metrics) -> None:
    """Each section leads with the 10 ms exposure jitter's ranking (issue 21 item 2)."""
    md = (page / "stabilization.md").read_text()
    for sid in SCENARIOS:
        section = md.split(f"## {sid}:", 1)[1]
        first = min(CONTROLLERS, key=lambda c: reference_metrics[sid, CONTROLLERS[c]]
                    ["jitter_urad"]["exposure"]["10 ms"]["total"])
        best = min(CONTROLLERS, key=lambda c: reference_metrics[sid, CONTROLLERS[c]]
                   ["los_rms_urad"]["total"])
        findings = section.split("\n\n", 2)[1]
        assert findings.startswith(f"10 ms exposure jitter (total), lowest first: {first} ")
        assert f"Total LOS RMS error, lowest first: {best} " in findings


def test_isolation_findings_name_the_quiet_frequencies_and_any_amplification() -> None:
    """The per-frequency values stand beside the headline, the frequencies not excited are
    named, and a negative headline is said in words (issue 21 item 1)."""
    from eots.report.stabilization_templates import _isolation

    rows = [{"frequency_hz": 0.07, "base_share": 0.001, "db": None, "excited": False},
            {"frequency_hz": 0.1, "base_share": 0.5, "db": -2.0, "excited": True},
            {"frequency_hz": 0.15, "base_share": 1.0, "db": -4.0, "excited": True}]
    metrics = {"pid": {"isolation_db": {"el": -3.5, "xel": None},
                       "isolation_by_frequency": {"el": rows},
                       "isolation_excited_fraction": 0.05,
                       "isolation_note": {"xel": "no periodic or random base motion"}}}
    text = " ".join(_isolation(metrics))
    assert ("Isolation in elevation (not excited, under 5 % of the largest base rate about "
            "that axis, so not counted: 0.07 Hz): PID -3.5 dB (0.1 Hz -2, 0.15 Hz -4)") in text
    assert ("PID amplifies the base motion in elevation: its LOS moves 3.5 dB more than the "
            "locked gimbal would at the excited base frequencies.") in text
    metrics["pid"]["isolation_db"]["el"] = 3.5
    assert "amplifies" not in " ".join(_isolation(metrics))


def test_assumptions_are_printed_from_the_scenarios(page) -> None:
    md = (page / "stabilization.md").read_text()
    for text in ("eots-2axis", "preset 'ship'", "preset 'vehicle'", "bandwidth 100 Hz",
                 "noise density 0.002 °/s/√Hz", "1 ms ZOH, encoder 0.01°, drive ±24 V",
                 "10 s (--quick; the preset runs 60 s)", "ramp 1°/s from 1 s"):
        assert text in md, text


def test_refuses_a_foreign_folder_without_force(tmp_path) -> None:
    (tmp_path / "notes.txt").write_text("mine")
    done = CliRunner().invoke(app, ["report", "stabilization", "--quick", "--out",
                                    str(tmp_path)])
    assert done.exit_code == 2
    errors = [ln for ln in done.stderr.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1 and "--force" in errors[0], done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def test_report_group_lists_both_pages() -> None:
    done = CliRunner().invoke(app, ["report", "--help"])
    assert done.exit_code == 0
    assert "frequency" in done.output and "stabilization" in done.output


def test_a_diverged_run_is_kept_in_the_table_findings_and_figures(page, tmp_path) -> None:
    from eots.report import stabilization as stab

    data = json.loads((page / "stabilization.json").read_text())["scenarios"]
    ok = [stab.Case("stab-ship", c, "ok", metrics=data["stab-ship"]["runs"][c]["metrics"])
          for c in ("nftsm", "aibsm")]
    lost = stab.Case("stab-ship", "pid", "diverged", message="diverged at t = 3 s")
    rows = stab.table_rows([*ok, lost])
    assert rows[2][:2] == ["PID", "diverged"] and set(rows[2][2:]) == {"—"}
    assert len(rows[2]) == len(stab.HEADER)
    text = " ".join(stab.findings({c.controller: c.metrics for c in ok},
                                  {"pid": lost.message}, 24.0))
    assert "PID diverged: diverged at t = 3 s" in text
    (tmp_path / "figures").mkdir()
    entries = stab._figures(tmp_path, "stab-ship", [lost])  # no run to draw
    for e in entries:
        assert (tmp_path / e["path"]).read_bytes()[:8] == PNG


def _budget_tables(md: str, sid: str) -> dict[str, dict[str, dict[str, str]]]:
    """Metric title -> source row -> controller label -> cell, from the Markdown."""
    section = md.split(f"## {sid}:", 1)[1].split("### Jitter budget", 1)[1]
    section = section.split("\n### ", 1)[0]
    tables = {}
    for block in section.split(", contribution c of each source:")[1:]:
        title = section[:section.index(block)].rsplit("\n", 1)[-1].split(
            ", contribution c")[0]
        lines = [ln for ln in block.splitlines() if ln.startswith("| ")]
        header = [c.strip() for c in lines[0].strip("|").split("|")]
        tables[title] = {r[0]: dict(zip(header[1:], r[1:], strict=True))
                         for r in ([c.strip() for c in ln.strip("|").split("|")]
                                   for ln in lines[1:])}
    return tables


def test_budget_is_printed_from_independent_runs(page, reference_metrics) -> None:
    """The jitter budget's cells (issue 21 item 5): the measured total is the main
    table's run, and a source's contribution √(m_all² − m_without²) is that of a run built
    here by hand without the source (the frictionless axis preset; a fixed base)."""
    from eots.analysis.jitter import exposure_jitter_urad
    from eots.analysis.metrics import summary
    from eots.config.presets import load_axis

    md = (page / "stabilization.md").read_text()
    tables = _budget_tables(md, "stab-vehicle")
    jitter = tables["10 ms exposure jitter total [µrad]"]
    sc = eots.load_scenario("stab-vehicle", "aibsm")
    sc = GimbalScenario.model_validate(sc.model_dump() | {"duration": QUICK_S})
    total = reference_metrics["stab-vehicle", "aibsm"]["jitter_urad"]["exposure"]["10 ms"]
    assert float(jitter["all sources (measured)"]["AIBSM"]) == pytest.approx(
        total["total"], rel=BUDGET_CELL_REL)
    frictionless = load_axis("frictionless")
    hand = sc.model_copy(update={"axes": tuple(
        a.model_copy(update={"axis": frictionless}) for a in sc.axes)})
    run = eots.simulate(hand)
    begin = run.signals["t"] >= summary(run)["transient_excluded_s"]
    without = math.hypot(*(exposure_jitter_urad(run.signals["t"][begin],
                                                run.signals[f"los_{a}"][begin], 0.010)
                           for a in ("el", "xel")))
    c = math.copysign(math.sqrt(abs(total["total"] ** 2 - without**2)),
                      total["total"] - without)
    assert float(jitter["friction (c)"]["AIBSM"]) == pytest.approx(c, rel=BUDGET_CELL_REL)


def test_budget_floor_of_a_still_los_is_zero_and_the_json_adds_up(page) -> None:
    """With every source off, a gimbal told to hold the LOS still does not move; the
    JSON's quadrature ratio is √(Σ c² + floor²) over the measured value."""
    data = json.loads((page / "stabilization.json").read_text())["scenarios"]
    for ctl in CONTROLLERS.values():
        entry = data["stab-ship"]["budget"][ctl]
        for title, parts in entry["contributions"].items():
            runs = entry["runs"]
            assert runs["all off"][title] == 0.0, (ctl, title)
            rss = math.sqrt(sum(c * c for c in parts.values()))
            assert entry["quadrature_ratio"][title] == pytest.approx(
                rss / runs["all sources"][title], rel=1e-12)
    section = (page / "stabilization.md").read_text().split("## stab-ship:", 1)[1]
    assert "√(Σ c² + floor²) over the measured 10 ms exposure jitter total: " in section


def test_loop_margins_are_printed_per_controller_and_axis(page) -> None:
    """The margins table (issue 21 item 7): the rate loop has them, the laws without a
    derivative at zero (NFTSM) say so; the JSON holds the same numbers."""
    md = (page / "stabilization.md").read_text()
    section = md.split("## stab-ship:", 1)[1].split("### Loop margins", 1)[1]
    rows = {tuple(c.strip() for c in ln.strip("|").split("|")[:2]): ln
            for ln in section.split("\n### ", 1)[0].splitlines() if ln.startswith("| ")}
    data = json.loads((page / "stabilization.json").read_text())["scenarios"]["stab-ship"]
    rig = data["loop_margins"]["rate-loop"]["elevation"]["rig"]
    assert f"| {rig['crossover_hz']:.3g} | {rig['phase_margin_deg']:.3g} |" in \
        rows["Rate loop", "elevation"]
    assert "not differentiable" in rows["NFTSM", "azimuth"]
