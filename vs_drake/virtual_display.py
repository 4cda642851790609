"""An X display for RenderEngineGl on a headless machine: the user's, or a private Xvfb.

Drake's RenderEngineGl renders through GLX, so it needs an X server even offscreen;
RenderEngineVtk (the default of ``camera: rendered``) does not (EGL). When DISPLAY is
unset and Xvfb is installed, :func:`ensure_display` starts one Xvfb for this process
(it picks a free display number itself, ``-displayfd``), points DISPLAY at it, and
stops it when the process exits.
"""

from __future__ import annotations

import atexit
import os
import select
import shutil
import subprocess

__all__ = ["DisplayUnavailableError", "ensure_display"]

_STARTUP_TIMEOUT_S = 10.0


class DisplayUnavailableError(RuntimeError):
    """No X display, and none could be started."""


def ensure_display() -> str:
    """The value of DISPLAY to render with, starting a private Xvfb if there is none."""
    if os.environ.get("DISPLAY"):
        return os.environ["DISPLAY"]
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        raise DisplayUnavailableError(
            "DISPLAY is not set and Xvfb is not installed (Debian: apt-get install xvfb)"
        )
    read_end, write_end = os.pipe()
    try:
        process = subprocess.Popen(
            [xvfb, "-displayfd", str(write_end), "-screen", "0", "640x480x24", "-nolisten", "tcp"],
            pass_fds=(write_end,),
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    finally:
        os.close(write_end)
    with os.fdopen(read_end) as announcement:
        ready, _, _ = select.select([announcement], [], [], _STARTUP_TIMEOUT_S)
        number = announcement.readline().strip() if ready else ""
    if not number.isdigit():
        process.kill()
        raise DisplayUnavailableError(f"Xvfb did not start within {_STARTUP_TIMEOUT_S:g} s")
    atexit.register(process.terminate)
    os.environ["DISPLAY"] = f":{number}"
    return os.environ["DISPLAY"]
