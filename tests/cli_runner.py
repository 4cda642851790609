"""Run the vs-drake command line as a user would: a fresh Python process."""

import subprocess
import sys


def run_cli(*args, cwd=None, timeout=300):
    return subprocess.run(
        [sys.executable, "-m", "vs_drake.cli", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=timeout,
    )
