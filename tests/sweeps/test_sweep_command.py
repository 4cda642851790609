"""vs-drake sweep as a user runs it: Ctrl-C, kill -9, resume, progress bar, bad input."""

import csv
import fcntl
import io
import os
import pty
import signal
import struct
import subprocess
import sys
import termios
import time
from pathlib import Path

import numpy as np
import psutil
import pytest
from cli_runner import run_cli
from sweep_cases import CLI_ARGS, as_written

from vs_drake.cli import main
from vs_drake.sweeps import dask_cluster
from vs_drake.sweeps.run_point import run_point

ROOT = Path(__file__).resolve().parents[2]
# 60 runs of 4 s (some 40 ms of work each here): long enough to be stopped half-way.
LONG_SWEEP = ["fig5a", "--set", "t_final=4", "--grid", "K=1:50:30"]
LONG_SWEEP += ["--grid", "scheme=proposed,corke", "--workers", "2"]
RUNS = 60


def start_sweep(out, *args, stderr=subprocess.PIPE):
    return subprocess.Popen(
        [sys.executable, "-m", "vs_drake.cli", "sweep", *args, "--out", str(out)],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=stderr,
        text=True,
        start_new_session=True,  # its own process group, as a shell gives a job
    )


def rows_in(path):
    text = path.read_text()
    complete = text[: text.rfind("\n") + 1]  # a kill may tear the last line, no other
    header, *rows = list(csv.reader(io.StringIO(complete)))
    return [dict(zip(header, row, strict=True)) for row in rows]


def wait_for_rows(path, count, process, timeout_s=60):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if path.exists() and len(path.read_text().splitlines()) > count:
            return
        assert process.poll() is None, process.communicate()
        time.sleep(0.02)
    raise AssertionError(f"fewer than {count} rows after {timeout_s} s")


def assert_gone(processes, timeout_s=10):
    deadline = time.monotonic() + timeout_s
    while (alive := [p for p in processes if _running(p)]) and time.monotonic() < deadline:
        time.sleep(0.02)  # (psutil.wait_procs polls others' processes far more slowly)
    assert not alive, f"left behind: {alive}"


def _running(process):
    try:
        return process.status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


def resume_and_check(out, rows_before):
    """Reruns the command: it skips the rows there, the file ends complete, in grid order."""
    completed = run_cli("sweep", *LONG_SWEEP, "--out", out, cwd=ROOT, timeout=120)
    assert completed.returncode == 0, completed.stderr
    assert f"{len(rows_before)} already in {out}, {RUNS - len(rows_before)} to run" in (
        completed.stderr
    )
    rows = rows_in(out)
    assert [(r["K"], r["scheme"]) for r in rows] == [
        (repr(float(k)), scheme) for k in np.linspace(1, 50, 30) for scheme in ("proposed", "corke")
    ]
    by_scenario = {r["scenario"]: r for r in rows}
    for before in rows_before:  # kept as written, not run again (the same wall time)
        assert by_scenario[before["scenario"]] == before
    for row in rows[::12]:  # and the figures are those of the run done here
        expected = as_written(run_point(row["scenario"]))
        assert {k: row[k] for k in expected} == expected


def test_ctrl_c_keeps_the_rows_and_the_same_command_resumes(tmp_path):
    out = tmp_path / "results.csv"
    process = start_sweep(out, *LONG_SWEEP)
    wait_for_rows(out, 5, process)
    family = psutil.Process(process.pid).children(recursive=True)
    os.killpg(process.pid, signal.SIGINT)  # what Ctrl-C does: the whole foreground group
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr
    assert "vs-drake: interrupted:" in stderr and "the same command resumes" in stderr
    assert_gone(family)
    rows = rows_in(out)
    assert 5 <= len(rows) < RUNS and len({r["scenario"] for r in rows}) == len(rows)
    assert all(r["verdict"] in ("stable", "marginal", "unstable") for r in rows)
    resume_and_check(out, rows)


def test_kill_9_keeps_the_rows_leaves_no_worker_and_resumes(tmp_path):
    out = tmp_path / "results.csv"
    process = start_sweep(out, *LONG_SWEEP)
    wait_for_rows(out, 5, process)
    family = psutil.Process(process.pid).children(recursive=True)
    assert len(family) >= 2  # the workers (and the server they are forked from)
    process.kill()  # the sweep alone: its workers must notice and go
    process.communicate(timeout=60)
    assert_gone(family)
    rows = rows_in(out)
    assert 5 <= len(rows) < RUNS and len({r["scenario"] for r in rows}) == len(rows)
    resume_and_check(out, rows)


def test_progress_bar_on_a_terminal_only(tmp_path):
    controller, terminal = pty.openpty()
    fcntl.ioctl(terminal, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))  # 100 columns
    process = start_sweep(tmp_path / "tty.csv", *CLI_ARGS, stderr=terminal)
    process.wait(timeout=120)
    os.close(terminal)
    shown = b""
    while True:
        try:
            chunk = os.read(controller, 65536)
        except OSError:  # EIO: the terminal's other end has closed
            break
        if not chunk:
            break
        shown += chunk
    os.close(controller)
    assert process.returncode == 0, shown.decode(errors="replace")
    assert b"12/12 [" in shown and b"run/s]" in shown  # count, elapsed<ETA, rate

    quiet = run_cli("sweep", *CLI_ARGS, "--out", tmp_path / "q.csv", cwd=ROOT, timeout=120)
    assert quiet.returncode == 0 and "run/s]" not in quiet.stderr and "%|" not in quiet.stderr
    # What it will do, that the seeds are alike (no seed field yet), what it did.
    assert all(line.startswith("sweep: ") for line in quiet.stderr.strip().splitlines())


@pytest.mark.parametrize(
    "args,message",
    [
        (["--grid", "K=1:60"], "--grid K: expected start:stop:count (three numbers), got '1:60'"),
        (["--grid", "Kp=1,2"], "--grid: unknown field 'Kp'"),
        (["--grid", "d=0:8:4"], "--grid d=2.6666666666666665: d: expected an integer"),
        (["--grid", "K=1,2", "--set", "K=3"], "--grid K: the field is also given by --set"),
        (["--grid", "K=1,2", "--seeds", "0"], "--seeds: expected an integer >= 1, got '0'"),
        (["--grid", "K=1,2", "--seeds", "many"], "--seeds: expected an integer >= 1"),
        (["--grid", "K=1,2", "--workers", "0"], "--workers: expected an integer >= 1, got '0'"),
        (["--grid", "K=1,2", "--scheduler", "tcp://127.0.0.1:9"], "cannot connect"),
        (["--grid", "K=1,2", "--scheduler", "banana"], "missing port number"),
        (["missing.yaml", "--grid", "K=1"], "no such file or packaged scenario 'missing.yaml'"),
    ],
)
def test_bad_sweeps_are_one_line_exit_2_and_no_output(tmp_path, capsys, args, message):
    source = [] if args[0].endswith(".yaml") else ["fig5a"]
    assert main(["sweep", *source, *args, "--out", str(tmp_path / "r.csv")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vs-drake: error: ") and message in lines[0]
    assert list(tmp_path.iterdir()) == []


def test_a_file_of_another_sweep_is_left_alone(tmp_path, capsys):
    out = tmp_path / "r.csv"
    assert main(["sweep", *CLI_ARGS, "--workers", "1", "--out", str(out)]) == 0
    before = out.read_bytes()
    assert main(["sweep", "fig5a", "--grid", "d=1,2", "--out", str(out)]) == 2
    assert "holds something else than this sweep" in capsys.readouterr().err
    assert out.read_bytes() == before


@pytest.fixture(autouse=True)
def quick_connect_timeout(monkeypatch):
    monkeypatch.setattr(dask_cluster, "CONNECT_TIMEOUT_S", 1.0)
