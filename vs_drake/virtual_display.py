"""An X display for RenderEngineGl on a headless machine: the user's, or a private Xvfb.

Drake's RenderEngineGl renders through GLX, so it needs an X server even offscreen;
RenderEngineVtk (the default of ``camera: rendered``) does not (EGL). When DISPLAY is
unset and Xvfb is installed, :func:`ensure_display` starts one Xvfb for this process
(it picks a free display number itself, ``-displayfd``), points DISPLAY at it, and
stops it when the process exits — at exit, or by the kernel's parent-death signal
when the process is killed or crashes.
"""

from __future__ import annotations

import atexit
import ctypes
import os
import select
import shutil
import signal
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
            preexec_fn=_die_with_parent,
        )
    except OSError as error:
        os.close(read_end)
        raise DisplayUnavailableError(f"could not start Xvfb ({error})") from None
    finally:
        os.close(write_end)
    with os.fdopen(read_end) as announcement:
        ready, _, _ = select.select([announcement], [], [], _STARTUP_TIMEOUT_S)
        number = announcement.readline().strip() if ready else ""
    if not number.isdigit():
        process.kill()
        process.wait()
        raise DisplayUnavailableError(f"Xvfb did not start within {_STARTUP_TIMEOUT_S:g} s")
    atexit.register(_stop, process)
    os.environ["DISPLAY"] = f":{number}"
    return os.environ["DISPLAY"]


def _die_with_parent() -> None:
    """In the child, before exec: SIGTERM when the parent dies (Linux prctl)."""
    pr_set_pdeathsig = 1
    ctypes.CDLL(None, use_errno=True).prctl(pr_set_pdeathsig, signal.SIGTERM)


def _stop(process: subprocess.Popen) -> None:
    process.terminate()
    process.wait(timeout=_STARTUP_TIMEOUT_S)
