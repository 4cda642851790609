"""Everything the analysis says about one scenario, as plain data (``vs-drake analyze``)."""

from __future__ import annotations

import math

from vs_drake.analysis.loops import loop_spec_from_scenario
from vs_drake.analysis.stability import k_max_of
from vs_drake.analysis.steady_state import ERROR_ORDERS, steady_state_errors_of

__all__ = ["scenario_report"]


def scenario_report(scenario) -> dict:
    """Poles, spectral radius, K_max and steady-state errors of a scenario's linear loop.

    JSON-ready: ``k_max`` is None when K has no upper limit; an unbounded
    steady-state error is the string "unbounded", an undefined one (unstable loop)
    None. Saturation is ignored (the analysis is linear); ``notes`` says so.
    """
    spec = loop_spec_from_scenario(scenario)
    K = float(scenario.K[0])
    poles = spec.poles(K)
    radius = spec.spectral_radius(K)
    limit = k_max_of(spec)
    errors = steady_state_errors_of(spec, K)
    notes = []
    if scenario.saturation is not None:
        notes.append(f"saturation {scenario.saturation} m/s ignored: the analysis is linear")
    return {
        "scenario": scenario.name,
        "scheme": spec.scheme,
        "robot": spec.robot,
        "Th": spec.Th,
        "n": spec.n,
        "Ts": spec.Th / spec.n,
        "d": spec.d,
        "K": K,
        "Kd": spec.Kd,
        "kv": spec.kv,
        "poles": [{"re": float(p.real), "im": float(p.imag), "abs": float(abs(p))} for p in poles],
        "spectral_radius": radius,
        "stable": bool(radius < 1.0),
        "k_max": limit if math.isfinite(limit) else None,
        "k_max_Th": limit * spec.Th if math.isfinite(limit) else None,
        "steady_state_error": {
            source: {order: _json_number(values[order]) for order in ERROR_ORDERS}
            for source, values in (("target", errors.target), ("dx_ref", errors.dx_ref))
        },
        "notes": notes,
    }


def _json_number(value: float):
    if math.isnan(value):
        return None
    if math.isinf(value):
        return "unbounded"
    return value
