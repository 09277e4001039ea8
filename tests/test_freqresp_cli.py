"""``eots freqresp`` and ``eots report frequency`` end to end (issue 12, items 1, 5, 6)."""

from __future__ import annotations

import json
import os

import pytest
from typer.testing import CliRunner

from eots.cli.main import app

runner = CliRunner()
LINEAR = ["sine-ideal", "--controller", "pid", "--axis", "frictionless", "--config"]


@pytest.fixture()
def linear_args(tmp_path) -> list[str]:
    """The frictionless PID loop without feed-forward (ideal)."""
    config = tmp_path / "pid.toml"
    config.write_text('[controller]\nkind = "pid"\nkp = 11843.5\nkd = 188.5\nki = 248050.2\n'
                      "coulomb_ff = 0.0\nviscous_ff = 0.0\n")
    return [*LINEAR, str(config)]


def _run(args: list[str]):
    return runner.invoke(app, args)


def test_json_schema_and_plot(linear_args, tmp_path) -> None:
    plot = tmp_path / "bode.png"
    out = _run(["freqresp", *linear_args, "--frequencies", "1,10", "--amplitude",
                "0.05 N*m,0.2 N*m", "--json", "--plot", str(plot)])
    assert out.exit_code == 0, out.output
    docs = json.loads(out.stdout)
    assert len(docs) == 2
    for doc, amplitude in zip(docs, (0.05, 0.2), strict=True):
        assert {"frequency_hz", "magnitude_db", "phase_deg", "harmonic_distortion", "input",
                "output", "amplitude", "units"} <= set(doc)
        assert doc["frequency_hz"] == [1.0, 10.0]
        assert doc["amplitude"] == pytest.approx(amplitude)
        assert (doc["input"], doc["output"]) == ("disturbance", "error")
        assert doc["units"]["magnitude"] == "dB re 1 rad/(N*m)"
        assert max(doc["harmonic_distortion"]) < 1e-6
    # linear loop: the two amplitudes give the same response
    assert docs[0]["magnitude_db"] == pytest.approx(docs[1]["magnitude_db"], abs=1e-6)
    assert plot.stat().st_size > 10_000


@pytest.mark.parametrize(("extra", "message"), [
    (["sine", "--frequencies", "10,600"],
     "test sine: 600 Hz is at or above the Nyquist rate 500 Hz"),
    (["sine", "--amplitude", "-1 N*m"], "amplitudes must be > 0"),
    (["sine", "--amplitude", "0.1 V"], "wrong dimension"),
    (["sine", "--fmin", "0.001", "--fmax", "1"], "needs a run of at least 8000 s"),
    (["sine", "--fmin", "10", "--fmax", "1"], "need 0 < fmin < fmax"),
    (["sine", "--output", "rate"], "unknown output 'rate'"),
    (["sine", "--input", "torque"], "--input 'torque'"),
    (["sine", "--jobs", str((os.cpu_count() or 1) + 1)], "jobs must lie between 1 and"),
])
def test_bad_input_one_line(extra, message) -> None:
    out = _run(["freqresp", *extra])
    assert out.exit_code == 2
    lines = [line for line in out.stderr.splitlines() if line.startswith("error:")]
    assert len(lines) == 1 and message in lines[0], out.stderr
    assert "Traceback" not in out.output


def test_report_frequency_page(tmp_path) -> None:
    out = _run(["report", "frequency", "--out", str(tmp_path), "--controllers", "pid",
                "--fmin", "0.5", "--fmax", "20", "--points", "3"])
    assert out.exit_code == 0, out.output
    page = (tmp_path / "frequency.md").read_text()
    rows = [line for line in page.splitlines() if line.startswith("| pid |")]
    assert len(rows) == 2  # two amplitudes
    assert "bandwidth (−3 dB) [Hz]" in page and "at 1 Hz" in page
    html = (tmp_path / "frequency.html").read_text()
    assert html.count("data:image/png;base64,") == 3
    data = json.loads((tmp_path / "frequency.json").read_text())
    assert 1.0 in data["pid"]["rejection"][0]["frequency_hz"]
    for name in ("tracking", "rejection", "linear-check"):
        assert (tmp_path / "figures" / f"frequency-{name}.png").exists()
