"""Bad input and faults on the surfaces added after the first hardening pass (issue 23).

Two-axis configuration and base motion, sampling limits, codegen, freqresp, report
frequency, campaign journals, full disks, symlinks in output folders, regular files
only, one configuration language. Each CLI case asserts the exit code, one ``error:``
line matching a pattern (no traceback) and that no file the user had was changed.
Full disks are simulated in-process by making the write raise ``ENOSPC``.
"""

from __future__ import annotations

import errno
import json
import math
import os
import warnings
from pathlib import Path

import pandas as pd
import pytest
from test_hardening_cli import assert_error, invoke, snapshot, user_files  # noqa: F401

from eots.cli import messages
from eots.config.budget import RunTooLarge, check_run_size
from eots.config.presets import ConfigError, load_scenario
from eots.io.outputs import OutputError, OutputFolder, atomic_write_all, read_manifest
from eots.io.paths import NotARegularFile, check_regular_file

SHORT = 'duration = "0.05 s"\n'
NO_CC = "no-such-compiler-eots"


@pytest.fixture(autouse=True)
def _fresh_messages(monkeypatch):
    monkeypatch.setattr(messages, "_shown", set())
    monkeypatch.setenv(messages.QUIET_ENV, "1")


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def fifo(path: Path) -> Path:
    os.mkfifo(path)
    return path


def no_space(*_args, **_kwargs):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def load(name: str, ctl: str = "pid", **overrides):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_scenario(name, ctl, overrides=overrides or None)


# --- regular files only -----------------------------------------------------------------


@pytest.mark.parametrize("make,reason", [
    (lambda p: fifo(p), r"is a FIFO \(named pipe\), not a TOML file"),
    (lambda p: p.mkdir(), r"is a folder, not a TOML file"),
])
def test_config_that_is_not_a_regular_file(tmp_path, make, reason) -> None:
    path = tmp_path / "c.toml"
    make(path)
    assert_error(invoke("run", "step", "--config", path), 2, reason)


def test_config_that_is_a_device() -> None:
    assert_error(invoke("run", "step", "--config", "/dev/zero"), 2,
                 r"/dev/zero: is a character device, not a TOML file")


@pytest.mark.parametrize("make,reason", [
    (lambda p: fifo(p), r"base_motion\.file: .*b\.csv: is a FIFO \(named pipe\), not a CSV"),
    (lambda p: p.mkdir(), r"base_motion\.file: .*b\.csv: is a folder, not a CSV file"),
    (lambda p: None, r"base_motion\.file: .*b\.csv: no such file"),
])
def test_base_motion_table_that_is_not_a_regular_file(tmp_path, make, reason) -> None:
    table = tmp_path / "b.csv"
    make(table)
    config = write(tmp_path / "c.toml",
                   SHORT + f'[base_motion]\nkind = "table"\nfile = "{table}"\n')
    before = snapshot(tmp_path)
    assert_error(invoke("run", "stab-ship", "--controller", "pid", "--config", config), 2, reason)
    assert snapshot(tmp_path) == before


def test_reference_table_that_is_a_fifo(tmp_path) -> None:
    table = fifo(tmp_path / "ref.csv")
    config = write(tmp_path / "c.toml",
                   SHORT + f'[reference]\nkind = "table"\nfile = "{table}"\nhold_last = true\n')
    assert_error(invoke("run", "step", "--controller", "pid", "--config", config), 2,
                 r"reference\.file: .*ref\.csv: is a FIFO")


def test_run_save_onto_a_fifo_is_refused(tmp_path) -> None:
    target = fifo(tmp_path / "t.csv")
    assert_error(invoke("run", "step", "--config", write(tmp_path / "s.toml", SHORT),
                        "--save", target), 2,
                 r"--save .*t\.csv: is a FIFO \(named pipe\), not a file an output may replace")
    assert target.is_fifo()


def test_an_output_onto_a_device_is_refused() -> None:
    from eots.io.outputs import check_file_target

    with pytest.raises(OutputError, match=r"--save /dev/full: is a character device"):
        check_file_target(Path("/dev/full"), "--save")
    with pytest.raises(OutputError, match=r"/dev/full: is a character device"), \
            atomic_write_all([Path("/dev/full")]):
        pass


def test_check_regular_file_names_each_kind(tmp_path) -> None:
    fifo(tmp_path / "p")
    for path, text in ((tmp_path / "p", "is a FIFO"), (tmp_path, "is a folder"),
                       (Path("/dev/null"), "is a character device"),
                       (tmp_path / "none", "no such file")):
        with pytest.raises(NotARegularFile, match=text):
            check_regular_file(path, "--x")
    assert check_regular_file(write(tmp_path / "f", "x")) == tmp_path / "f"


def test_storage_that_is_a_fifo_is_refused_without_opening_it(tmp_path) -> None:
    from eots.campaigns.storage import StorageError, check_storage_file

    with pytest.raises(StorageError, match=r"--storage .*db: is a FIFO"):
        check_storage_file(fifo(tmp_path / "t.db"))


# --- sampling limits --------------------------------------------------------------------


@pytest.mark.parametrize("scenario,config,pattern", [
    ("stab-ship", '[base_motion]\nkind = "random"\nroll = "0.01 (deg/s)**2/Hz"\n'
     'high = "5 kHz"\n',
     r"base_motion\.high: 5000 Hz is at or above the Nyquist rate 500 Hz of the 1 ms "
     r"plant step"),
    ("stab-ship", '[base_motion]\nkind = "sines"\nroll = [{amplitude = "1 deg/s", '
     'frequency = "3 kHz"}]\n', r"base_motion\.roll\[0\]\.frequency: 3000 Hz .*Nyquist rate "
     r"500 Hz"),
    ("step-ideal", '[disturbance]\nsines = [{amplitude = "0.1 N*m", frequency = "6 kHz"}]\n',
     r"disturbance\.sines\[0\]\.frequency: 6000 Hz .*Nyquist rate 5000 Hz of the 0\.1 ms "
     r"plant step \(solver\.step\)"),
    ("step-ideal", '[disturbance]\nnoise = {std = "0.1 N*m", bandwidth = "5 kHz"}\n',
     r"disturbance\.noise\.bandwidth: 5000 Hz is at or above the Nyquist rate 5000 Hz"),
    ("sine", '[reference]\nkind = "sine"\ncomponents = [{amplitude = "1 deg", '
     'frequency = "600 Hz"}]\n', r"reference\.components\[0\]\.frequency: 600 Hz .*Nyquist "
     r"rate 500 Hz of the 1 ms controller sample period \(rig\.sample_period\)"),
])
def test_content_at_or_above_nyquist_is_refused(tmp_path, scenario, config, pattern) -> None:
    path = write(tmp_path / "c.toml", SHORT + config)
    before = snapshot(tmp_path)
    assert_error(invoke("run", scenario, "--controller", "pid", "--config", path), 2, pattern)
    assert snapshot(tmp_path) == before


def test_two_axis_noise_above_nyquist_names_the_axis() -> None:
    from eots.config.gimbal_scenario import GimbalScenario
    from eots.config.presets import scenario_data, validate

    data = scenario_data("stab-ship", "pid")
    data["axes"][0]["disturbance"]["noise"]["bandwidth"] = "3 kHz"
    with pytest.raises(ConfigError, match=r"axes\.azimuth\.disturbance\.noise\.bandwidth: "
                                          r"3000 Hz .*Nyquist rate 500 Hz"):
        validate(GimbalScenario, data, "scenario stab-ship")


def test_content_just_below_nyquist_is_accepted() -> None:
    sc = load("step-ideal", disturbance={"sines": [{"amplitude": "0.1 N*m",
                                                     "frequency": "4999 Hz"}]})
    assert sc.disturbance.sines[0].frequency == pytest.approx(4999.0, rel=1e-12)


def test_freqresp_test_sine_above_the_plant_nyquist_on_an_ideal_loop(tmp_path) -> None:
    assert_error(invoke("freqresp", "sine-ideal", "--controller", "pid", "--frequencies",
                        "10,8000"), 2,
                 r"test sine: 8000 Hz is at or above the Nyquist rate 5000 Hz of the 0\.1 ms "
                 r"plant step")


# --- bounded work -----------------------------------------------------------------------


def test_two_axis_run_of_1e7_s_is_refused_with_steps_and_memory(tmp_path) -> None:
    config = write(tmp_path / "c.toml", 'duration = "1e7 s"\n')
    assert_error(invoke("run", "stab-ship", "--controller", "pid", "--config", config), 2,
                 r"duration = 1e\+07 s with solver\.step = 0\.001 s .*needs 1e\+10 steps, "
                 r"[\d.]+ GiB of input tables \(limits: 1e\+08 steps")


def test_two_axis_input_tables_are_counted() -> None:
    sc = load("stab-ship", duration="1e6 s")
    with pytest.raises(RunTooLarge, match=r"1e\+09 steps, 8\.2 GiB of input tables"):
        check_run_size(sc)
    size = check_run_size(sc, allow_large=True)
    assert size.steps == pytest.approx(1e9, rel=1e-9)
    # ship motion: 100 rows/s × 7 columns; two 5 Hz noise tables: 100 rows/s × 2 columns
    assert size.table_bytes == pytest.approx(1e6 * 8 * (100 * 7 + 2 * 100 * 2), rel=1e-12)


def test_campaign_whose_runs_add_up_beyond_the_limit(tmp_path) -> None:
    assert_error(invoke("campaign", "montecarlo", "sine", "--runs", "200", "--duration",
                        "6e4 s", "--out", tmp_path / "mc.csv"), 2,
                 r"campaign: 200 runs need at least 1\.2e\+10 plant steps in all "
                 r"\(limit 1e\+10\)")
    assert list(tmp_path.iterdir()) == []


def test_campaign_with_one_run_beyond_the_limit() -> None:
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "2", "--duration",
                        "1e6 s"), 2, r"needs 1e\+09 steps")


def test_step_campaign_counts_the_traces_it_keeps() -> None:
    """A step's settling measures need its trace: 1e4 s at 1 ms logs 1e7 rows a run,
    within the step limit but beyond the logs' (issue 22: found when the step went to
    one sample; before, 200 such runs asked for 45 GiB at once)."""
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "2", "--duration",
                        "2e4 s"), 2, r"GiB of logs")


def test_ten_thousand_frequencies_are_refused_with_an_estimate() -> None:
    freqs = ",".join(f"{1 + i * 0.01:.2f}" for i in range(10_000))
    assert_error(invoke("freqresp", "sine", "--controller", "pid", "--frequencies", freqs), 2,
                 r"10000 frequencies × 1 amplitudes are 10000 runs \(limit 1000\) of at least "
                 r"[\d.e+]+ plant steps")


# --- freqresp ---------------------------------------------------------------------------


@pytest.mark.parametrize("args,pattern", [
    (["--frequencies", ""], r"--frequencies '': empty item"),
    (["--frequencies", " , "], r"--frequencies ' , ': empty item"),
    (["--amplitude", ""], r"--amplitude '': empty item"),
])
def test_freqresp_empty_lists_are_refused(args, pattern) -> None:
    assert_error(invoke("freqresp", "sine", "--controller", "pid", *args), 2, pattern)


def test_freqresp_on_a_two_axis_scenario_is_refused() -> None:
    assert_error(invoke("freqresp", "stab-ship", "--controller", "pid"), 2,
                 r"eots freqresp supports one-axis scenarios only; 'stab-ship' is a two-axis")


def test_campaign_on_a_two_axis_scenario_is_refused() -> None:
    assert_error(invoke("campaign", "montecarlo", "stab-ship", "--controller", "pid",
                        "--runs", "1"), 2, r"eots campaign supports one-axis scenarios only")


def test_freqresp_plot_onto_a_fifo_is_refused(tmp_path) -> None:
    plot = fifo(tmp_path / "b.png")
    assert_error(invoke("freqresp", "sine", "--plot", plot), 2, r"--plot .*b\.png: is a FIFO")


# --- codegen ----------------------------------------------------------------------------


def test_codegen_does_not_follow_a_symlink_out_of_its_folder(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("CC", NO_CC)
    outside = write(tmp_path / "outside.h", "/* precious */\n")
    gen = tmp_path / "gen"
    gen.mkdir()
    (gen / "eots_pid.h").symlink_to(outside)
    assert_error(invoke("codegen", "--controller", "pid", "--out", gen), 2,
                 r"non-empty folder that eots did not create .*--force")
    done = invoke("codegen", "--controller", "pid", "--out", gen, "--force")
    assert done.exit_code == 0, done.output
    assert outside.read_text() == "/* precious */\n"
    assert not (gen / "eots_pid.h").is_symlink()
    assert "EOTS_PID_KP" in (gen / "eots_pid.h").read_text()
    assert read_manifest(gen)["files"] == ["eots_pid.c", "eots_pid.h"]


def test_codegen_float_constant_out_of_range_is_bad_input(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("CC", NO_CC)
    config = write(tmp_path / "c.toml", "[controller]\nkind = \"pid\"\nkp = 1e39\nki = 0\n"
                                        "kd = 100\n")
    out = tmp_path / "gen"
    assert_error(invoke("codegen", "--controller", "pid", "--config", config, "--precision",
                        "float", "--out", out), 2,
                 r"EOTS_PID_KP: constant 1e\+39 is outside the float range; use --precision "
                 r"double")
    assert not out.exists()


def test_codegen_full_disk_leaves_no_partial_file(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("CC", NO_CC)
    out = tmp_path / "gen"
    first = invoke("codegen", "--controller", "pid", "--out", out)
    assert first.exit_code == 0, first.output
    before = snapshot(out)
    monkeypatch.setattr(Path, "write_text", no_space)
    assert_error(invoke("codegen", "--controller", "aibsm", "--out", out), 2,
                 r"--out .*gen: cannot write \(No space left on device\)")
    assert snapshot(out) == before
    assert [p.name for p in out.iterdir() if p.name.startswith(".")] == []


def test_codegen_out_is_a_file(user_files) -> None:  # noqa: F811
    before = snapshot(user_files)
    assert_error(invoke("codegen", "--controller", "pid", "--out", user_files / "notes.txt"),
                 2, "exists and is not a directory")
    assert snapshot(user_files) == before


# --- report frequency -------------------------------------------------------------------


def test_report_frequency_refuses_a_foreign_folder(user_files) -> None:  # noqa: F811
    (user_files / "frequency.md").write_text("# mine\n")
    before = snapshot(user_files)
    assert_error(invoke("report", "frequency", "--out", user_files, "--controllers", "pid"), 2,
                 r"non-empty folder that eots did not create .*--force")
    assert snapshot(user_files) == before


def test_report_frequency_out_is_a_file(user_files) -> None:  # noqa: F811
    before = snapshot(user_files)
    assert_error(invoke("report", "frequency", "--out", user_files / "notes.txt"), 2,
                 "exists and is not a directory")
    assert snapshot(user_files) == before


def test_report_frequency_on_a_two_axis_scenario(tmp_path) -> None:
    assert_error(invoke("report", "frequency", "--out", tmp_path / "o", "--scenario",
                        "stab-ship", "--controllers", "pid"), 2,
                 r"one-axis scenarios only; 'stab-ship' is a two-axis scenario")
    assert not [p for p in (tmp_path / "o").rglob("*") if p.is_file()]


# --- output folders and atomic pairs -----------------------------------------------------


def test_output_folder_refuses_a_symlinked_subfolder_leading_out(tmp_path) -> None:
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    write(outside / "frequency-tracking.png", "precious")
    out = tmp_path / "out"
    out.mkdir()
    (out / "figures").symlink_to(outside)
    before = snapshot(outside)
    folder = OutputFolder(out, "test", force=True)
    with pytest.raises(OutputError, match=r"figures is a symlink leading out of the folder"), \
            folder.staging() as tmp:
            (tmp / "figures").mkdir()
            write(tmp / "figures" / "frequency-tracking.png", "new")
    assert snapshot(outside) == before


def test_output_folder_replaces_a_symlinked_file_without_following_it(tmp_path) -> None:
    outside = write(tmp_path / "outside.md", "precious")
    out = tmp_path / "out"
    out.mkdir()
    (out / "frequency.md").symlink_to(outside)
    with OutputFolder(out, "test", force=True).staging() as tmp:
        write(tmp / "frequency.md", "page")
    assert outside.read_text() == "precious"
    assert (out / "frequency.md").read_text() == "page" and not (out / "frequency.md").is_symlink()


def test_atomic_write_all_changes_nothing_when_one_file_fails(user_files) -> None:  # noqa: F811
    before = snapshot(user_files)
    with pytest.raises(ZeroDivisionError), \
            atomic_write_all([user_files / "notes.txt", user_files / "report.md"]) as (a, _):
        a.write_text("new notes")
        raise ZeroDivisionError
    assert snapshot(user_files) == before


# --- eots run --save on a full disk -------------------------------------------------------


def test_run_save_on_a_full_disk_keeps_the_earlier_trace_and_sidecar(tmp_path,
                                                                      monkeypatch) -> None:
    config = write(tmp_path / "s.toml", SHORT)
    trace = tmp_path / "t.csv"
    first = invoke("run", "step", "--config", config, "--save", trace)
    assert first.exit_code == 0, first.output
    before = snapshot(tmp_path)
    monkeypatch.setattr(pd.DataFrame, "to_csv", no_space)
    assert_error(invoke("run", "sine", "--config", config, "--save", trace), 2,
                 r"cannot write .*t\.csv: No space left on device")
    assert snapshot(tmp_path) == before  # the step trace beside the step sidecar
    assert json.loads((tmp_path / "t.csv.json").read_text())["scenario"]["name"] == "step"


def test_run_save_through_a_symlink_replaces_the_link_only(tmp_path) -> None:
    outside = write(tmp_path / "outside.csv", "precious\n")
    folder = tmp_path / "runs"
    folder.mkdir()
    (folder / "t.csv").symlink_to(outside)
    done = invoke("run", "step", "--config", write(tmp_path / "s.toml", SHORT), "--save",
                  folder / "t.csv")
    assert done.exit_code == 0, done.output
    assert outside.read_text() == "precious\n"
    assert not (folder / "t.csv").is_symlink()


# --- campaign journals --------------------------------------------------------------------

HEADER = {"key": "x", "total": 1, "command": "eots campaign"}


@pytest.mark.parametrize("content,pattern", [
    (b"\xff\xfe\x00garbage", r"campaign journal .*: not UTF-8 text"),
    (b'{"key": "ab', r"line 1 is not JSON"),
    (b"[1, 2]\n", r"line 1 is not a campaign header"),
    (json.dumps(HEADER).encode() + b"\nnot json\n{}\n", r"line 2 is not JSON"),
    (json.dumps(HEADER).encode() + b'\n{"case": "0", "run": {}}\n',
     r"line 2 is not a finished run"),
    (b"", r"line 1 is not a campaign header"),
])
def test_corrupt_journal_on_resume_is_one_line(tmp_path, content, pattern) -> None:
    journal = tmp_path / "mc.csv.incomplete.jsonl"
    journal.write_bytes(content)
    before = snapshot(tmp_path)
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "1", "--duration",
                        "0.05 s", "--out", tmp_path / "mc.csv", "--resume"), 2,
                 pattern + r".*--force starts the campaign over")
    assert snapshot(tmp_path) == before


@pytest.mark.parametrize("make,pattern", [
    (lambda p: p.mkdir(), r"is a folder, not a campaign journal"),
    (lambda p: fifo(p), r"is a FIFO \(named pipe\), not a campaign journal"),
    (lambda p: p.symlink_to(p.with_name("elsewhere.jsonl")), r"is a symlink"),
])
def test_journal_that_is_not_a_regular_file(tmp_path, make, pattern) -> None:
    make(tmp_path / "mc.csv.incomplete.jsonl")
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "1", "--duration",
                        "0.05 s", "--out", tmp_path / "mc.csv", "--resume"), 2, pattern)
    assert not (tmp_path / "mc.csv").exists()


def test_a_journal_cut_short_in_its_last_line_is_resumed(tmp_path) -> None:
    out = tmp_path / "mc.csv"
    first = invoke("campaign", "montecarlo", "step", "--runs", "2", "--duration", "0.05 s",
                   "--out", out)
    assert first.exit_code == 0, first.output
    journal = tmp_path / "mc.csv.incomplete.jsonl"
    from eots.campaigns.journal import Journal

    cases = _montecarlo_cases(2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        j = Journal(out, cases, "t")
        j.open(resume=False, force=True)
        j.add(0, {"diverged": False, "rms_error_deg": 1.0})
        j.close(complete=False)
    journal.write_text(journal.read_text() + '{"case": 1, "ru')  # killed mid-line
    out.unlink()
    done = invoke("campaign", "montecarlo", "step", "--runs", "2", "--duration", "0.05 s",
                  "--out", out, "--resume")
    assert done.exit_code == 0, done.output
    assert "resuming: 1 of 2 runs already done" in done.stderr
    assert len(pd.read_csv(out)) == 2 and not journal.exists()


def _montecarlo_cases(runs: int):
    from eots.campaigns.montecarlo import Spread, monte_carlo

    return monte_carlo(load("step", "nftsm", duration="0.05 s"), runs, 0, Spread())


def test_force_starts_over_from_a_corrupt_journal(tmp_path) -> None:
    journal = tmp_path / "mc.csv.incomplete.jsonl"
    journal.write_bytes(b"\xff garbage")
    done = invoke("campaign", "montecarlo", "step", "--runs", "1", "--duration", "0.05 s",
                  "--out", tmp_path / "mc.csv", "--force")
    assert done.exit_code == 0, done.output
    assert len(pd.read_csv(tmp_path / "mc.csv")) == 1 and not journal.exists()


def test_campaign_full_disk_on_the_csv_keeps_the_journal(tmp_path, monkeypatch) -> None:
    monkeypatch.setattr(pd.DataFrame, "to_csv", no_space)
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "2", "--duration",
                        "0.05 s", "--out", tmp_path / "mc.csv"), 2,
                 r"cannot write .*mc\.csv: No space left on device; the runs are kept in "
                 r".*mc\.csv\.incomplete\.jsonl")
    assert not (tmp_path / "mc.csv").exists()
    lines = (tmp_path / "mc.csv.incomplete.jsonl").read_text().splitlines()
    assert len(lines) == 3  # header and both runs: --resume finishes without rerunning
    assert not [p for p in tmp_path.iterdir() if ".eots-tmp-" in p.name]


def test_campaign_full_disk_on_the_journal(tmp_path, monkeypatch) -> None:
    monkeypatch.setattr(os, "fsync", no_space)
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "2", "--duration",
                        "0.05 s", "--out", tmp_path / "mc.csv"), 2,
                 r"cannot write .*mc\.csv\.incomplete\.jsonl: No space left on device; the "
                 r"runs recorded before are kept, add --resume")
    assert not (tmp_path / "mc.csv").exists()


# --- one configuration language ------------------------------------------------------------


def test_gains_take_their_units_or_bare_si_numbers() -> None:
    bare = load("step", controller={"kind": "pid", "kp": 2500.0, "ki": 0.0, "kd": 100.0,
                                    "coulomb_ff": 0.5, "viscous_ff": 0.02, "ff_width": 1e-3})
    units = load("step", controller={"kind": "pid", "kp": "2500 1/s**2", "ki": "0 1/s**3",
                                     "kd": "100 1/s", "coulomb_ff": "0.5 N*m",
                                     "viscous_ff": "0.02 N*m*s/rad",
                                     "ff_width": f"{math.degrees(1e-3)} deg/s"})
    for name in ("kp", "ki", "kd", "coulomb_ff", "viscous_ff", "ff_width"):
        assert getattr(units.controller, name) == pytest.approx(
            getattr(bare.controller, name), rel=1e-12), name


@pytest.mark.parametrize("field,value,pattern", [
    ("coulomb_ff", "0.5 N", r"controller\.pid\.coulomb_ff: '0\.5 N' has the wrong dimension"),
    ("kp", "2500 rad/s**2", r"controller\.pid\.kp: '2500 rad/s\*\*2' has the wrong dimension"),
    ("kd", "100 blargs", r"controller\.pid\.kd: unknown unit"),
])
def test_gains_with_a_wrong_unit_name_the_field(tmp_path, field, value, pattern) -> None:
    table = {"kind": "pid", "kp": 2500, "ki": 0, "kd": 100} | {field: value}
    text = "[controller]\n" + "".join(f"{k} = {json.dumps(v)}\n" for k, v in table.items())
    config = write(tmp_path / "c.toml", SHORT + text)
    assert_error(invoke("run", "step", "--controller", "pid", "--config", config), 2, pattern)


def test_axis_preset_name_in_a_one_axis_config(tmp_path) -> None:
    config = write(tmp_path / "c.toml", SHORT + 'axis = "frictionless"\n')
    trace = tmp_path / "t.csv"
    done = invoke("run", "step", "--controller", "pid", "--config", config, "--save", trace)
    assert done.exit_code == 0, done.output
    side = json.loads((tmp_path / "t.csv.json").read_text())
    assert side["scenario"]["axis"]["name"] == "frictionless"


@pytest.mark.parametrize("scenario,config,pattern", [
    ("step", 'axis = "nope"\n', r"axis: unknown axis preset 'nope'; valid: .*frictionless"),
    ("step", 'nominal = "nope"\n', r"nominal: unknown axis preset 'nope'"),
    ("stab-ship", 'gimbal = "nope"\n', r"gimbal: unknown gimbal preset 'nope'"),
    ("stab-ship", 'base_motion = "calm-sea"\n', r"base_motion: unknown base-motion preset"),
])
def test_unknown_preset_names_in_a_config(tmp_path, scenario, config, pattern) -> None:
    path = write(tmp_path / "c.toml", SHORT + config)
    assert_error(invoke("run", scenario, "--controller", "pid", "--config", path), 2, pattern)


def test_base_motion_preset_name_in_a_two_axis_config() -> None:
    sc = load("stab-ship", base_motion="vehicle")
    assert sc.base_motion == load("stab-vehicle").base_motion


@pytest.mark.parametrize("args,pattern", [
    (["campaign", "grid", "step", "--set", "rig.drive_limit=24"],
     r"rig\.drive_limit: needs a unit, e\.g\. \"24\.0 V\""),
    (["freqresp", "sine", "--amplitude", "0.1"],
     r"--amplitude: needs a unit, e\.g\. \"0\.1 N\*m\""),
])
def test_a_dimensional_flag_value_needs_its_unit(args, pattern) -> None:
    assert_error(invoke(*args), 2, pattern)


def test_a_bare_gain_in_a_grid_is_si(tmp_path) -> None:
    done = invoke("campaign", "grid", "step", "--controller", "pid", "--duration", "0.05 s",
                  "--set", "controller.kp=2500,3000", "--out", tmp_path / "g.csv")
    assert done.exit_code == 0, done.output
    assert list(pd.read_csv(tmp_path / "g.csv")["controller.kp"]) == [2500.0, 3000.0]
