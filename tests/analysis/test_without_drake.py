"""vs_drake.analysis runs without loading pydrake (numpy, python-control only)."""

import subprocess
import sys

SCRIPT = """
import sys
from vs_drake.analysis import k_max, k_max_table, steady_state_errors, output_tfs
import vs_drake.analysis.transfer_functions
k_max("corke", Th=0.04, d=2, n=10, robot="transfer_function")
output_tfs("proposed", K=1.0, Th=0.04, d=2)
loaded = sorted(m for m in sys.modules if m.split(".")[0] == "pydrake")
print(loaded)
"""


def test_the_analysis_never_imports_pydrake():
    completed = subprocess.run(
        [sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=120
    )
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.strip() == "[]"
