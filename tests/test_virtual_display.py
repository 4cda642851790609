"""ensure_display: the user's DISPLAY, a private Xvfb, or a one-line reason why not."""

import os
import shutil
import signal
import subprocess
import sys
import time

import pytest

from vs_drake import virtual_display
from vs_drake.virtual_display import DisplayUnavailableError, ensure_display


def test_an_existing_display_is_used_as_it_is(monkeypatch):
    monkeypatch.setenv("DISPLAY", ":42")
    monkeypatch.setattr(shutil, "which", lambda name: pytest.fail("must not look for Xvfb"))
    assert ensure_display() == ":42"


def test_without_display_or_xvfb_the_error_says_what_to_install(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.setattr(virtual_display.shutil, "which", lambda name: None)
    with pytest.raises(DisplayUnavailableError, match=r"apt-get install xvfb") as caught:
        ensure_display()
    assert "\n" not in str(caught.value)


def _wait_until_gone(path: str, seconds: float = 5.0) -> bool:
    deadline = time.monotonic() + seconds
    while os.path.exists(path) and time.monotonic() < deadline:
        time.sleep(0.05)
    return not os.path.exists(path)


def test_an_xvfb_that_cannot_start_is_a_one_line_error(monkeypatch, tmp_path):
    not_executable = tmp_path / "Xvfb"
    not_executable.write_text("")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.setattr(virtual_display.shutil, "which", lambda name: str(not_executable))
    with pytest.raises(DisplayUnavailableError, match=r"could not start Xvfb") as caught:
        ensure_display()
    assert "\n" not in str(caught.value)
    assert "DISPLAY" not in os.environ


@pytest.mark.skipif(shutil.which("Xvfb") is None, reason="Xvfb is not installed")
def test_a_private_xvfb_dies_with_a_killed_process():
    script = (
        "import sys, time\n"
        "from vs_drake.virtual_display import ensure_display\n"
        "print(ensure_display(), flush=True)\n"
        "time.sleep(60)\n"
    )
    environment = {key: value for key, value in os.environ.items() if key != "DISPLAY"}
    child = subprocess.Popen(
        [sys.executable, "-c", script], env=environment, stdout=subprocess.PIPE, text=True
    )
    display = child.stdout.readline().strip()
    assert display.startswith(":") and display[1:].isdigit(), display
    socket = f"/tmp/.X11-unix/X{display[1:]}"
    assert os.path.exists(socket)
    child.send_signal(signal.SIGKILL)  # no atexit: the parent-death signal must do it
    child.wait()
    assert _wait_until_gone(socket)


@pytest.mark.skipif(shutil.which("Xvfb") is None, reason="Xvfb is not installed")
def test_a_private_xvfb_serves_the_process_and_stops_with_it():
    script = "from vs_drake.virtual_display import ensure_display; print(ensure_display())"
    environment = {key: value for key, value in os.environ.items() if key != "DISPLAY"}
    out = subprocess.run(
        [sys.executable, "-c", script], env=environment, capture_output=True, text=True, check=True
    )
    display = out.stdout.strip()
    assert display.startswith(":") and display[1:].isdigit(), display
    # Xvfb's socket goes with it when the process that started it has exited.
    assert _wait_until_gone(f"/tmp/.X11-unix/X{display[1:]}")
