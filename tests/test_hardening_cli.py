"""Bad input and faults at the command line, outputs, kill and resume (issue 10 items 2-4, 6).

Each case asserts the exit code, that the error is one line (``error: ...`` on stderr,
no traceback), and that no file the user had was changed.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from eots.cli import messages
from eots.cli.main import COMMANDS, app, real_command
from eots.io.outputs import MANIFEST, OutputError, OutputFolder, atomic_write, read_manifest
from eots.sim.result import Result

EOTS = str(Path(sys.executable).with_name("eots"))
SHORT = 'duration = "0.05 s"\n'
DIVERGING = 'duration = "0.3 s"\n[solver]\nmax_rate = "0.01 rad/s"\n'


@pytest.fixture(autouse=True)
def _fresh_messages(monkeypatch):
    """Each invocation is a command of its own: warnings shown once per command."""
    monkeypatch.setattr(messages, "_shown", set())
    monkeypatch.setenv(messages.QUIET_ENV, "0")


@pytest.fixture
def user_files(tmp_path) -> Path:
    """A folder holding files of the user's that no failed command may touch."""
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "notes.txt").write_text("my notes\n")
    (folder / "trace.json").write_text('{"mine": true}\n')
    (folder / "report.md").write_text("# my report\n")
    return folder


@pytest.fixture
def read_only(tmp_path) -> Path:
    """A folder where files cannot be created (root ignores permission bits: /sys)."""
    if os.geteuid() == 0:
        return Path("/sys")
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    return folder


def snapshot(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def invoke(*args):
    return CliRunner().invoke(app, [str(a) for a in args], prog_name="eots")


def assert_error(result, code: int, pattern: str) -> str:
    """Exit ``code``, exactly one ``error:`` line matching ``pattern``, no traceback."""
    assert result.exit_code == code, result.output
    assert "Traceback" not in result.output
    errors = [line for line in result.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1, result.stderr
    assert re.search(pattern, errors[0]), errors[0]
    return errors[0]


@pytest.fixture
def short_config(tmp_path) -> Path:
    path = tmp_path / "short.toml"
    path.write_text(SHORT)
    return path


# --- eots run: outputs checked before the run -----------------------------------------


@pytest.mark.parametrize("option,name", [("--save", "t.csv"), ("--plot", "f.png")])
def test_run_output_into_a_read_only_folder(option, name, read_only) -> None:
    before = set(os.listdir(read_only))
    assert_error(invoke("run", "step", option, read_only / name), 2,
                 rf"{option} .*cannot write in folder")
    assert set(os.listdir(read_only)) == before


@pytest.mark.parametrize("option,name", [("--save", "t.csv"), ("--plot", "f.png")])
def test_run_output_onto_a_directory(option, name, user_files) -> None:
    target = user_files / name
    target.mkdir()
    (target / "inside.txt").write_text("kept")
    before = snapshot(user_files)
    assert_error(invoke("run", "step", option, target), 2, "is a directory")
    assert snapshot(user_files) == before


@pytest.mark.parametrize("option,name,allowed", [("--save", "t.xlsx", ".csv"),
                                                 ("--plot", "f.jpg", ".png")])
def test_run_output_with_an_unknown_extension(option, name, allowed, user_files) -> None:
    before = snapshot(user_files)
    assert_error(invoke("run", "step", option, user_files / name), 2,
                 rf"unknown extension .*{re.escape(allowed)}")
    assert snapshot(user_files) == before


def test_run_output_into_a_missing_folder(user_files) -> None:
    assert_error(invoke("run", "step", "--save", user_files / "nope" / "t.csv"), 2,
                 "does not exist")
    assert not (user_files / "nope").exists()


def test_run_unknown_controller() -> None:
    assert_error(invoke("run", "step", "--controller", "lqr"), 2, "valid: nftsm, aibsm")


def test_run_config_missing(user_files) -> None:
    assert_error(invoke("run", "step", "--config", user_files / "none.toml"), 2, "no such file")


def test_run_config_not_toml(user_files) -> None:
    before = snapshot(user_files)
    assert_error(invoke("run", "step", "--config", user_files / "notes.txt"), 2, "not valid TOML")
    assert snapshot(user_files) == before


@pytest.mark.parametrize("args,pattern", [
    (["run", "step", "--bogus"], r"No such option: --bogus \(see 'eots run --help'\)"),
    (["run"], "Missing argument"),
    (["frobnicate"], "No such command"),
    (["reproduce", "--jobs", "0"], "--jobs"),
    (["campaign", "montecarlo", "step", "--processes", "0"], "--processes"),
])
def test_usage_errors_are_one_line(args, pattern) -> None:
    assert_error(invoke(*args), 2, pattern)


# --- eots run: what it writes -------------------------------------------------------------


def test_save_csv_names_its_sidecar_after_the_file(user_files, short_config) -> None:
    before = snapshot(user_files)
    done = invoke("run", "step", "--config", short_config, "--save", user_files / "trace.csv")
    assert done.exit_code == 0, done.output
    assert re.search(r"wrote .*trace\.csv: \d+ samples x \d+ signals, t = 0 to 0\.0\d+ s, "
                     r"scenario in .*trace\.csv\.json", done.stderr)
    after = snapshot(user_files)
    assert {k: after[k] for k in before} == before  # trace.json (the user's) untouched
    assert set(after) - set(before) == {"trace.csv", "trace.csv.json"}
    back = Result.load(user_files / "trace.csv")
    assert back.scenario["name"] == "step" and back.success
    assert not list(user_files.glob(".*eots-tmp*"))


def test_load_still_reads_the_old_sidecar_name(tmp_path, short_config) -> None:
    done = invoke("run", "step", "--config", short_config, "--save", tmp_path / "run.csv")
    assert done.exit_code == 0, done.output
    (tmp_path / "run.csv.json").rename(tmp_path / "run.json")  # as written before 0.2
    assert Result.load(tmp_path / "run.csv").scenario["name"] == "step"


def test_diverged_run_exits_4_and_keeps_the_partial_trace(tmp_path, user_files) -> None:
    config = tmp_path / "div.toml"
    config.write_text(DIVERGING)
    before = snapshot(user_files)
    done = invoke("run", "step", "--config", config, "--save", user_files / "d.csv", "--json")
    line = assert_error(done, 4, r"diverged at t = [\d.e-]+ s: .*state: angle=")
    assert "max_rate" in line
    assert done.stdout == ""  # no metrics of a failed run
    assert "partial: diverged" in done.stderr
    back = Result.load(user_files / "d.csv")
    assert back.success is False and "diverged" in back.message
    assert 0 < back.t[-1] < 0.3
    after = snapshot(user_files)
    assert {k: after[k] for k in before} == before


def test_diverged_run_without_save_writes_nothing(tmp_path) -> None:
    config = tmp_path / "div.toml"
    config.write_text(DIVERGING)
    before = snapshot(tmp_path)
    assert_error(invoke("run", "step", "--config", config), 4, "diverged at t =")
    assert snapshot(tmp_path) == before


def test_quiet_silences_known_warnings(short_config) -> None:
    """In a real process (pytest captures warnings in this one)."""
    command = [EOTS, "run", "step", "--config", str(short_config)]
    loud = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert loud.returncode == 0, loud.stderr
    assert loud.stderr.count("warning: scenario 'step': stiction") == 1  # once, not per use
    env = os.environ | {messages.QUIET_ENV: "0"}
    quiet = subprocess.run([EOTS, "--quiet", *command[1:]], capture_output=True, text=True,
                           timeout=300, env=env)
    assert quiet.returncode == 0, quiet.stderr
    assert "warning" not in quiet.stderr
    assert quiet.stdout == loud.stdout  # the same metrics


def test_version() -> None:
    from importlib.metadata import version

    done = invoke("--version")
    assert done.exit_code == 0 and done.stdout.strip() == f"eots {version('eots')}"


# --- atomic files and manifest folders ----------------------------------------------------


def test_atomic_write_keeps_the_old_file_when_writing_fails(user_files) -> None:
    target = user_files / "report.md"
    before = snapshot(user_files)
    with pytest.raises(ZeroDivisionError), atomic_write(target) as tmp:
        tmp.write_text("half")
        raise ZeroDivisionError
    assert snapshot(user_files) == before  # no temporary file left either


def test_output_folder_refuses_a_foreign_folder_unless_forced(user_files) -> None:
    before = snapshot(user_files)
    folder = OutputFolder(user_files, "test")
    with pytest.raises(OutputError, match="non-empty folder that eots did not create"):
        folder.check()
    forced = OutputFolder(user_files, "test", force=True)
    with forced.staging() as tmp:
        (tmp / "metrics.json").write_text("{}")
    after = snapshot(user_files)
    assert {k: after[k] for k in before} == before  # forced: theirs kept beside ours
    assert read_manifest(user_files)["files"] == ["metrics.json"]


def test_output_folder_removes_stale_results_and_marks_completion(tmp_path) -> None:
    out = tmp_path / "out"
    with OutputFolder(out, "first").staging() as tmp:
        (tmp / "figures").mkdir()
        (tmp / "figures" / "old.png").write_bytes(b"png")
        (tmp / "report.md").write_text("one")
    assert read_manifest(out)["complete"] is True
    with OutputFolder(out, "second").staging() as tmp:
        (tmp / "report.md").write_text("two")
    assert not (out / "figures" / "old.png").exists()  # stale: written by the first run only
    manifest = read_manifest(out)
    assert (manifest["command"], manifest["files"], manifest["complete"]) == (
        "second", ["report.md"], True)
    assert [p.name for p in out.iterdir()] == sorted([MANIFEST, "report.md", "figures"]) or \
        set(p.name for p in out.iterdir()) == {MANIFEST, "report.md", "figures"}


def test_output_folder_failure_keeps_the_previous_complete_set(tmp_path) -> None:
    out = tmp_path / "out"
    with OutputFolder(out, "first").staging() as tmp:
        (tmp / "report.md").write_text("one")
    before = snapshot(out)
    with pytest.raises(RuntimeError), OutputFolder(out, "second").staging() as tmp:
        (tmp / "report.md").write_text("half")
        raise RuntimeError("killed")
    assert snapshot(out) == before
    assert not [p for p in out.iterdir() if p.name.startswith(".eots-staging")]


def test_manifest_entries_outside_the_folder_are_never_deleted(tmp_path, user_files) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / MANIFEST).write_text(json.dumps({"eots_manifest": 1, "complete": True,
                                            "files": ["../mine/notes.txt"]}))
    before = snapshot(user_files)
    with OutputFolder(out, "test").staging() as tmp:
        (tmp / "a.txt").write_text("a")
    assert snapshot(user_files) == before


# --- eots reproduce -----------------------------------------------------------------------


def test_reproduce_out_is_a_file(user_files) -> None:
    before = snapshot(user_files)
    assert_error(invoke("reproduce", "--quick", "--out", user_files / "notes.txt"), 2,
                 "not a directory")
    assert snapshot(user_files) == before


def test_reproduce_refuses_a_non_empty_folder_it_did_not_create(user_files) -> None:
    before = snapshot(user_files)
    assert_error(invoke("reproduce", "--quick", "--out", user_files), 2,
                 "did not create .*--force")
    assert snapshot(user_files) == before


def test_reproduce_out_read_only(read_only) -> None:
    assert_error(invoke("reproduce", "--quick", "--out", read_only / "out"), 2,
                 "cannot create it")


# --- eots campaign ------------------------------------------------------------------------


def test_campaign_out_read_only(read_only) -> None:
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "1", "--out",
                        read_only / "mc.csv"), 2, "cannot write in folder")


def test_campaign_out_onto_a_directory(user_files) -> None:
    (user_files / "mc.csv").mkdir()
    before = snapshot(user_files)
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "1", "--out",
                        user_files / "mc.csv"), 2, "is a directory")
    assert snapshot(user_files) == before


def test_campaign_out_must_be_csv(user_files) -> None:
    before = snapshot(user_files)
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "1", "--out",
                        user_files / "notes.txt"), 2, r"unknown extension '\.txt'; use \.csv")
    assert snapshot(user_files) == before


def test_campaign_resume_needs_out() -> None:
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "1", "--resume"), 2,
                 "--resume needs --out")


@pytest.mark.parametrize("address", ["foo", "tcp://nonsense:::", "tcp://127.0.0.1:notaport"])
def test_campaign_malformed_dask_address(address) -> None:
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "1", "--dask", address),
                 2, rf"--dask {re.escape(address)}: cannot connect")


def test_campaign_dask_and_local_cluster_together() -> None:
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "1", "--dask",
                        "tcp://127.0.0.1:1", "--local-cluster", "1"), 2, "not both")


def _journal(path: Path, header: dict, runs: int) -> None:
    lines = [header] + [{"case": i, "run": {"diverged": False}} for i in range(runs)]
    path.write_text("".join(json.dumps(x) + "\n" for x in lines))


def test_campaign_refuses_to_overwrite_an_unfinished_campaign(tmp_path) -> None:
    journal = tmp_path / "mc.csv.incomplete.jsonl"
    _journal(journal, {"key": "x", "total": 3, "command": "eots campaign"}, 1)
    before = snapshot(tmp_path)
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "3", "--duration",
                        "0.05 s", "--out", tmp_path / "mc.csv"), 2,
                 r"unfinished campaign .*\(1 of 3 runs done\); add --resume")
    assert snapshot(tmp_path) == before


def test_campaign_resume_refuses_other_cases(tmp_path) -> None:
    journal = tmp_path / "mc.csv.incomplete.jsonl"
    _journal(journal, {"key": "other", "total": 3, "command": "eots campaign grid x"}, 2)
    before = snapshot(tmp_path)
    assert_error(invoke("campaign", "montecarlo", "step", "--runs", "3", "--duration",
                        "0.05 s", "--out", tmp_path / "mc.csv", "--resume"), 2,
                 "holds a campaign with other cases")
    assert snapshot(tmp_path) == before


def test_processes_above_the_core_count_are_capped_with_a_warning(tmp_path) -> None:
    done = invoke("campaign", "montecarlo", "step", "--runs", "2", "--duration", "0.05 s",
                  "--processes", "64", "--out", tmp_path / "mc.csv")
    assert done.exit_code == 0, done.output
    cores = os.cpu_count()
    assert f"warning: --processes 64 is more than the {cores} CPU cores; using {cores}" \
        in done.stderr
    assert len(pd.read_csv(tmp_path / "mc.csv")) == 2
    assert not (tmp_path / "mc.csv.incomplete.jsonl").exists()


def test_grid_prints_one_row_per_point_with_whole_column_names(tmp_path) -> None:
    done = invoke("campaign", "grid", "step", "--set", "axis.friction.mu=0.8,1.2",
                  "--duration", "0.05 s")
    assert done.exit_code == 0, done.output
    assert "grid points" in done.stdout
    for name in ("axis.friction.mu", "settling_time_001deg_s", "steady_state_error_deg",
                 "control_variation_V_per_s"):
        assert name in done.stdout  # never cut to "settl…"
    assert "…" not in done.stdout
    rows = [line for line in done.stdout.splitlines() if re.match(r"│ [01] ", line)]
    assert len(rows) == 2


# --- eots tune ----------------------------------------------------------------------------


def test_tune_needs_a_family() -> None:
    assert_error(invoke("tune"), 2, r"give --family: one of .*step.*, or 'all'")


def test_tune_unknown_family() -> None:
    assert_error(invoke("tune", "--family", "nope"), 2, "valid: .*step.*, all")


def test_tune_storage_not_sqlite(user_files) -> None:
    before = snapshot(user_files)
    assert_error(invoke("tune", "--family", "step", "--storage", user_files / "notes.txt"), 2,
                 "is not an SQLite database")
    assert snapshot(user_files) == before


def test_tune_storage_is_a_directory(user_files) -> None:
    before = snapshot(user_files)
    assert_error(invoke("tune", "--family", "step", "--storage", user_files), 2,
                 "is a directory")
    assert snapshot(user_files) == before


def test_tune_storage_in_a_read_only_folder(read_only) -> None:
    assert_error(invoke("tune", "--family", "step", "--storage", read_only / "t.db"), 2,
                 "cannot write in folder")


@pytest.mark.slow
def test_tune_refuses_another_plan_and_keeps_the_study(tmp_path) -> None:
    import optuna

    db = tmp_path / "t.db"
    first = invoke("tune", "--family", "step", "--controller", "pid", "--trials", "1",
                   "--seed", "1", "--storage", db)
    assert first.exit_code in (0, 3), first.output
    before = db.read_bytes()
    assert_error(invoke("tune", "--family", "step", "--controller", "pid", "--trials", "1",
                        "--seed", "2", "--storage", db), 2,
                 r"made by another plan: differs in seed \(1 stored, 2 now\).*--fresh")
    assert db.read_bytes() == before
    again = invoke("tune", "--family", "step", "--controller", "pid", "--trials", "2",
                   "--seed", "1", "--storage", db)  # same plan, larger budget: resumed
    assert again.exit_code in (0, 3), again.output
    study = optuna.load_study(study_name="step-pid", storage=f"sqlite:///{db}")
    assert len(study.trials) == 2


@pytest.mark.slow
def test_tune_finishes_every_controller_then_exits_3(tmp_path) -> None:
    done = invoke("tune", "--family", "step", "--trials", "2", "--storage", tmp_path / "t.db")
    line = assert_error(done, 3, r"no feasible trial for \d controller\(s\): step-")
    failed = re.findall(r"step-(\w+)", line)
    summarised = re.findall(r"^  (nftsm|aibsm|pid) +objective", done.stdout, re.M)
    assert failed and summarised  # some failed, the others are summarised
    assert sorted(failed + summarised) == ["aibsm", "nftsm", "pid"]


@pytest.mark.slow
def test_two_tune_runs_on_one_storage_share_the_study(tmp_path) -> None:
    import optuna

    db = tmp_path / "shared.db"
    command = [EOTS, "-q", "tune", "--family", "step", "--controller", "pid", "--trials", "3",
               "--storage", str(db)]
    procs = [subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              text=True) for _ in range(2)]
    for proc in procs:
        _, err = proc.communicate(timeout=600)
        assert proc.returncode in (0, 3), err
        assert "Traceback" not in err
    study = optuna.load_study(study_name="step-pid", storage=f"sqlite:///{db}")
    complete = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    assert 3 <= len(complete) <= 4  # the budget is shared (each may finish one in flight)


# --- kill and resume ----------------------------------------------------------------------


def _alive(pid: int) -> bool:
    import psutil

    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


@pytest.mark.slow
def test_sigkill_of_a_campaign_keeps_its_finished_chunks_and_resume_finishes(tmp_path) -> None:
    RUNS = 200  # 4 chunks of 64 (2 threads × 32 runs): the journal grows chunk by chunk
    out = tmp_path / "mc.csv"
    journal = tmp_path / "mc.csv.incomplete.jsonl"
    command = [EOTS, "-q", "campaign", "montecarlo", "sine", "--runs", str(RUNS), "--seed", "3",
               "--duration", "20 s", "--processes", "2", "--out", str(out)]
    parent = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    deadline = time.monotonic() + 300
    done = 0
    try:
        while time.monotonic() < deadline and parent.poll() is None:
            done = len(journal.read_text().splitlines()) - 1 if journal.exists() else 0
            if done >= 1:
                break
            time.sleep(0.05)
        assert parent.poll() is None, "the campaign ended before it could be killed"
        assert 1 <= done < RUNS
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait(timeout=10)
    finally:
        if _alive(parent.pid):
            os.kill(parent.pid, signal.SIGKILL)
    assert not out.exists()  # nothing half-written looks complete
    kept = len(journal.read_text().splitlines()) - 1
    resumed = subprocess.run([*command, "--resume"], capture_output=True, text=True,
                             timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    assert re.search(rf"resuming: {kept} of {RUNS} runs already done", resumed.stderr)
    frame = pd.read_csv(out)
    assert list(frame["case"]) == list(range(RUNS))
    assert not frame["rms_error_deg"].isna().any()
    assert not journal.exists()


@pytest.mark.slow
def test_sigkill_of_reproduce_leaves_no_worker_and_no_complete_looking_folder(tmp_path) -> None:
    import psutil

    out = tmp_path / "out"
    parent = subprocess.Popen([EOTS, "-q", "reproduce", "--quick", "--jobs", "2", "--out",
                               str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    deadline = time.monotonic() + 120
    workers: list[int] = []
    try:
        while time.monotonic() < deadline and parent.poll() is None:
            workers = [p.pid for p in psutil.Process(parent.pid).children(recursive=True)
                       if "spawn_main" in " ".join(p.cmdline())]
            if len(workers) >= 2:
                break
            time.sleep(0.1)
        assert parent.poll() is None and len(workers) >= 2
        time.sleep(1.0)  # the workers are busy running
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait(timeout=10)
        gone_by = time.monotonic() + 10
        while any(_alive(w) for w in workers) and time.monotonic() < gone_by:
            time.sleep(0.1)
        assert not [w for w in workers if _alive(w)], "workers survived their parent"
    finally:
        for pid in [parent.pid, *workers]:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)
    manifest = read_manifest(out)
    assert manifest is None or manifest["complete"] is False
    assert not (out / "report.md").exists()


# --- start-up -----------------------------------------------------------------------------


def test_import_and_cli_load_no_heavy_package() -> None:
    code = ("import sys, eots, eots.cli.main; heavy = ('pint', 'scipy', 'numba', 'optuna', "
            "'pandas', 'matplotlib'); print([m for m in heavy if m in sys.modules])")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    assert done.stdout.strip() == "[]"


def test_lazy_public_names_resolve() -> None:
    import eots

    assert eots.simulate.__name__ == "simulate"
    assert set(eots.__all__) <= set(dir(eots))
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        eots.nope  # noqa: B018


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_the_listed_help_is_the_command_help(name) -> None:
    """``eots --help`` shows COMMANDS' text without importing; it must match the command's."""
    real = real_command(name)
    assert " ".join((real.help or "").split()).startswith(COMMANDS[name][1])


def test_the_fast_controller_list_is_the_registry() -> None:
    from eots.catalog import BUILTIN_CONTROLLER_IDS
    from eots.control.registry import controller_ids

    assert controller_ids() == BUILTIN_CONTROLLER_IDS


def test_worker_counts_above_the_cores_are_capped(capsys) -> None:
    cores = os.cpu_count()
    assert messages.capped_workers(cores + 62, "--jobs") == cores
    assert f"--jobs {cores + 62} is more than the {cores} CPU cores" in capsys.readouterr().err
    assert messages.capped_workers(1, "--jobs") == 1
    assert messages.capped_workers(None, "--jobs") is None


@pytest.mark.slow
def test_local_cluster_listens_on_loopback_without_dashboard() -> None:
    """Every socket of the cluster is on 127.0.0.1, and the dashboard page is not served
    (distributed always keeps an HTTP server for its health routes)."""
    import urllib.error
    import urllib.request

    import psutil

    from eots.cli.campaign import Where, _client

    where = Where(dask=None, local_cluster=1, host="127.0.0.1", dashboard=False, processes=1,
                  out=None, resume=False, force=False)
    with _client(where) as client:
        info = client.scheduler_info()
        me = psutil.Process()
        listening = [c.laddr.ip for p in (me, *me.children(recursive=True))
                     for c in p.net_connections(kind="inet") if c.status == psutil.CONN_LISTEN]
        assert listening and set(listening) == {"127.0.0.1"}, listening
        port = info["services"]["dashboard"]
        with pytest.raises(urllib.error.HTTPError, match="404"):
            urllib.request.urlopen(f"http://127.0.0.1:{port}/status", timeout=10)


def test_python_dash_m_is_the_command() -> None:
    """``python -m eots`` runs the ``eots`` command: the same output and exit code."""
    module = subprocess.run([sys.executable, "-m", "eots", "list"], capture_output=True,
                            text=True, timeout=120)
    script = subprocess.run([EOTS, "list"], capture_output=True, text=True, timeout=120)
    assert module.returncode == script.returncode == 0
    assert module.stdout == script.stdout
    bad = subprocess.run([sys.executable, "-m", "eots", "nope"], capture_output=True,
                         text=True, timeout=120)
    assert bad.returncode == 2 and "(see 'eots --help')" in bad.stderr
