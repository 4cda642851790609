"""Analysis of the paper's loops (Section 3): transfer functions, stability, steady-state errors.

numpy only, and python-control for the ``TransferFunction`` objects of
:mod:`~vs_drake.analysis.transfer_functions` (imported on first use, it takes ~1 s):
nothing here imports pydrake. The loops are the block diagrams the simulator runs;
:mod:`vs_drake.analysis.loops` says where that departs from the paper's algebra.

How high can I set K for my delay and rates?

    from vs_drake.analysis import k_max
    k_max("corke", Th=0.04, d=2)            # 15.45 1/s: K·T_h = 0.618 (Fig. 5c)
    k_max("proposed", Th=0.04, d=2, n=10, robot="transfer_function")   # Eq. (35)
    k_max_table("corke", Th=0.04, d=np.arange(16)[:, None], n=np.arange(1, 101),
                robot="transfer_function")  # 16 x 100 limits at once
"""

from importlib import import_module

from vs_drake.analysis.loops import SCHEMES, LoopSpec, check_gain, loop_spec_from_scenario
from vs_drake.analysis.report import scenario_report
from vs_drake.analysis.robot_model import (
    ROBOTS,
    robot_polynomials,
    state_space_polynomials,
    zoh_resample,
)
from vs_drake.analysis.stability import (
    closed_loop_poles,
    k_max,
    k_max_of,
    k_max_table,
    spectral_radius,
)
from vs_drake.analysis.steady_state import (
    ERROR_ORDERS,
    SteadyStateErrors,
    sinusoid_error_amplitude,
    sinusoid_error_amplitude_of,
    steady_state_errors,
    steady_state_errors_of,
)

__all__ = [
    "SCHEMES",
    "ROBOTS",
    "ERROR_ORDERS",
    "LoopSpec",
    "SteadyStateErrors",
    "check_gain",
    "loop_spec_from_scenario",
    "robot_polynomials",
    "state_space_polynomials",
    "zoh_resample",
    "closed_loop_poles",
    "spectral_radius",
    "k_max",
    "k_max_table",
    "k_max_of",
    "steady_state_errors",
    "steady_state_errors_of",
    "scenario_report",
    "sinusoid_error_amplitude",
    "sinusoid_error_amplitude_of",
    "robot_tf",
    "output_tfs",
    "error_tfs",
    "gain_loop_tf",
]

_TRANSFER_FUNCTIONS = ("robot_tf", "output_tfs", "error_tfs", "gain_loop_tf")


def __getattr__(name: str):
    # python-control takes ~1 s to import: load it only when a TransferFunction is asked for.
    if name in _TRANSFER_FUNCTIONS:
        value = getattr(import_module("vs_drake.analysis.transfer_functions"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'vs_drake.analysis' has no attribute {name!r}")
