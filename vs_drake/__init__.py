"""vs_drake: visual servoing with delayed camera images, as exact multi-rate Drake diagrams.

The control schemes of Perez-Vidal, Gracia, Garcia and Cervera, "Visual Control of
Robots with Delayed Images", Advanced Robotics 23 (2009) — the proposed scheme
(Fig. 2), Corke and Good's (Fig. 1), Corke's with a d-step predictor (Eq. 31) and
the PD controller of Ref. [13] — built as Drake Diagrams from LeafSystems
(:mod:`vs_drake.systems`) and simulated with Drake's Simulator.

Notation and conventions (the paper's, Table 1):

- one scalar loop per decoupled Cartesian axis; positions in m, velocities in m/s;
- Δx = x_t − x_r, measured by the camera every T_h and delayed by d samples,
  V(z) = k_v z^-d; Δx_Ref is the desired Δx; x_rRef = x_t − Δx_Ref;
- the kinematic loop runs at T_h, the low-level loop at T_s = T_h/n, with
  T_h = n·T_s exactly in floating point (:mod:`vs_drake.timing`);
- every signal is at rest before t = 0 and commands before t = 0 are zero;
- the command ẋ_rCont(k) computed at t_k from Δx(k−d), x_r(k) and the predictor is
  held over [t_k, t_{k+1}): the camera's d is the only delay in the loop.

Typical use::

    from vs_drake import load_scenario, simulate
    result = simulate(load_scenario("fig6c", ["scheme=corke"]))
    print(result.max_abs_error(5.0))
"""

from importlib import import_module

__all__ = [
    "Scenario",
    "ScenarioError",
    "SimulationResult",
    "build_diagram",
    "load_scenario",
    "simulate",
    "write_csv",
]
__version__ = "0.1.0"

# Imported on first use (PEP 562), so that the pydrake-free parts (vs_drake.analysis,
# vs_drake.low_level_model) can be imported without loading Drake.
_LAZY = {
    "Scenario": "vs_drake.scenario",
    "ScenarioError": "vs_drake.scenario",
    "load_scenario": "vs_drake.scenario",
    "SimulationResult": "vs_drake.simulate",
    "simulate": "vs_drake.simulate",
    "write_csv": "vs_drake.simulate",
    "build_diagram": "vs_drake.builder",
}


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name]), name)
        # Importing vs_drake.simulate binds the *module* to vs_drake.simulate; the
        # function of the same name must win, as with an eager import.
        globals()[name] = value
        return value
    raise AttributeError(f"module 'vs_drake' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + list(_LAZY))
