"""One way of writing outputs (issue 20 item 3, docs/decisions.md "Numbers", "Outputs").

Every JSON output goes through ``eots.io.jsonout.dumps_finite`` (a non-finite number is
refused with its key named), and every folder output, identify's included, is an
``eots.io.outputs.OutputFolder`` with ``eots-manifest.json``.
"""

from __future__ import annotations

import ast
import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import eots
from eots.cli.main import app
from eots.io.jsonout import NonFiniteError, dumps_finite
from eots.io.outputs import MANIFEST, OutputError, OutputFolder, read_manifest

SRC = Path(eots.__file__).parent
runner = CliRunner()

#: modules that may call ``json.dumps``/``json.dump``, and why it is not an output
JSON_ALLOWED = {
    "io/jsonout.py": "the policy itself",
    "campaigns/journal.py": "cases_key: a digest of the cases (hashed, never written)",
    "campaigns/tuning.py": "a round trip normalising the plan before comparing it with "
                           "the one optuna stored (tuples become lists)",
}


def _json_writers(path: Path) -> list[int]:
    """Lines of ``path`` that call ``json.dumps``/``json.dump`` (or a name imported so)."""
    tree = ast.parse(path.read_text(), str(path))
    names = {a.asname or a.name for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)
             and node.module == "json" for a in node.names if a.name in ("dump", "dumps")}
    lines = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        f = node.func
        if (isinstance(f, ast.Attribute) and f.attr in ("dump", "dumps")
                and isinstance(f.value, ast.Name) and f.value.id == "json") or (
                isinstance(f, ast.Name) and f.id in names):
            lines.append(node.lineno)
    return lines


def test_json_is_written_only_through_dumps_finite() -> None:
    found = {p.relative_to(SRC).as_posix(): lines for p in sorted(SRC.rglob("*.py"))
             if (lines := _json_writers(p))}
    outside = {name: lines for name, lines in found.items() if name not in JSON_ALLOWED}
    assert not outside, f"json.dumps outside eots.io.jsonout (use dumps_finite): {outside}"
    unused = sorted(set(JSON_ALLOWED) - set(found))
    assert not unused, f"allow-list entries without a json.dumps: remove them: {unused}"


def test_dumps_finite_names_the_key_and_converts_numpy() -> None:
    with pytest.raises(NonFiniteError, match=r"^runs\[1\]\.rms is nan, not a finite number"):
        dumps_finite({"runs": [{"rms": 1.0}, {"rms": np.float64("nan")}]})
    with pytest.raises(NonFiniteError, match=r"^x\[2\] is inf"):
        dumps_finite({"x": np.array([0.0, 1.0, np.inf])})
    assert json.loads(dumps_finite({"x": np.array([1, 2]), "y": math.inf},
                                   non_finite="null")) == {"x": [1, 2], "y": None}


# --- command surfaces ---------------------------------------------------------------------

def test_a_trace_sidecar_refuses_a_nan_and_writes_nothing(tmp_path) -> None:
    from eots.sim.result import Result

    result = Result({"t": np.arange(3.0), "angle": np.zeros(3)}, {"name": "step"},
                    {"step_s": math.nan})
    with pytest.raises(NonFiniteError, match=r"^meta\.step_s is nan"):
        result.save(tmp_path / "trace.csv")
    assert list(tmp_path.iterdir()) == []


class _Response:
    """A stand-in for a measured response whose JSON holds a NaN outside the nulled arrays."""

    points = failures = ()

    def to_dict(self) -> dict:
        return {"frequency_hz": [1.0], "magnitude_db": [None], "amplitude": math.nan}


@pytest.mark.filterwarnings("ignore::eots.config.plant.StribeckWarning")
def test_freqresp_json_refuses_a_nan_naming_the_key(monkeypatch) -> None:
    import eots.analysis.freqresp as freqresp

    monkeypatch.setattr(freqresp, "frequency_response", lambda *a, **k: [_Response()])
    result = runner.invoke(app, ["freqresp", "sine-ideal", "--controller", "pid", "--axis",
                                 "frictionless", "--frequencies", "1", "--json"])
    assert result.exit_code == 2, result.output
    assert "error: amplitude is nan, not a finite number" in result.stderr


def test_identify_json_refuses_a_nan_naming_the_key(tmp_path, monkeypatch) -> None:
    import eots.identify.outputs as outputs
    from eots.identify.io import STATIC_SI, csv_bytes
    from eots.model.friction import steady_state_friction

    real = outputs.static_entries
    monkeypatch.setattr(outputs, "static_entries",
                        lambda fit: real(fit) | {"Fc": {"value": math.nan}})
    speed = np.geomspace(1e-3, 2.0, 12)
    velocity = np.concatenate([speed, -speed])
    data = tmp_path / "static.csv"
    data.write_bytes(csv_bytes({"velocity": velocity, "torque": steady_state_friction(
        velocity, 1.4, 1.6, 0.05, 0.4)}, STATIC_SI, STATIC_SI))
    result = runner.invoke(app, ["identify", "static", str(data), "--json"])
    assert result.exit_code == 2, result.output
    assert "Fc.value is nan, not a finite number" in result.stderr


# --- one manifest -------------------------------------------------------------------------

def test_identify_writes_the_eots_manifest_and_keeps_the_other_commands_files(tmp_path) -> None:
    from eots.identify.io import output_folder, write_outputs

    out = tmp_path / "fit"
    write_outputs(output_folder(out, "static"), {"static.json": b"{}", "identified.toml": b"s"})
    write_outputs(output_folder(out, "presliding"), {"presliding.json": b"{}",
                                                     "identified.toml": b"p"})
    manifest = read_manifest(out)
    assert manifest["complete"] is True and manifest["command"] == "eots identify presliding"
    assert manifest["written_by"] == {"identified.toml": "eots identify presliding",
                                      "presliding.json": "eots identify presliding",
                                      "static.json": "eots identify static"}
    _, removed = write_outputs(output_folder(out, "presliding"), {"presliding.json": b"1"})
    assert removed == [out / "identified.toml"]  # its own earlier file; static's stays
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST, "presliding.json", "static.json"]


def test_a_folder_of_an_older_identify_is_refused_then_adopted_with_force(tmp_path) -> None:
    from eots.identify.io import LEGACY_MANIFEST, output_folder, write_outputs

    (tmp_path / LEGACY_MANIFEST).write_text(json.dumps(
        {"tool": "eots identify", "files": {"static.json": "static"}}))
    (tmp_path / "static.json").write_text("{}")
    with pytest.raises(OutputError, match=f"older eots identify .{LEGACY_MANIFEST}.*--force"):
        output_folder(tmp_path, "static")
    write_outputs(output_folder(tmp_path, "static", force=True), {"static.json": b"[]"})
    assert sorted(p.name for p in tmp_path.iterdir()) == [MANIFEST, "static.json"]
    assert read_manifest(tmp_path)["files"] == ["static.json"]


def test_an_unshared_folder_replaces_the_whole_earlier_set(tmp_path) -> None:
    for command, name in (("eots one", "a.txt"), ("eots two", "b.txt")):
        folder = OutputFolder(tmp_path, command)
        with folder.staging() as tmp:
            (tmp / name).write_text(command)
    assert {p.name for p in tmp_path.iterdir()} == {MANIFEST, "b.txt"}
    assert read_manifest(tmp_path)["written_by"] == {"b.txt": "eots two"}
