"""Stability limits and steady-state errors from the analysis, checked by simulation (Section 3).

Three panels (``stability.png``), all at T_h = 0.04 s:

- the limit K_max·T_h against the delay d = 0…15 for every scheme in the discrete
  kinematic framework, R(z) = Int(z): 2 for the proposed scheme whatever d (the
  perfect predictor removes the delay from its loop, Eq. 32), 2 sin(π/(4d + 2)) for
  Corke's (0.618 at d = 2, Fig. 5c);
- K_max·T_h against n = T_h/T_s = 1…50 for the Eq. (35) low level, d = 2, with
  Fig. 6's gain K·T_h = 0.4 (Eq. 33);
- |F2(e^{jωT_h})|, the target-to-error frequency response, for both schemes in both
  frameworks (Fig. 5a, K = 1, and Fig. 6d, K = 10), with the simulated steady-state
  error amplitudes of those panels at ω = π/2 rad/s.

Points on the first two panels are limits found by simulating the Drake diagram
(bisection on the growth of its free response, :func:`simulated_gain_limit`).

Summary rows (one per claim): the paper's limits 2 and 0.618 at d = 2; Fig. 6's
stable/unstable verdicts at K = 0.4/T_h from the spectral radius; Props. 2–4 from
the final-value theorem; the analytic limits against simulation (within 0.5 %); the
sinusoid error amplitudes against simulation (within 1 %); and Eqs. (29) and (31)'s
F2 = 0 in the discrete ideal framework, which the block diagram does not give
(Der(z)·Int(z) = 1/z): reported as not reproduced, with the amplitude found.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from vs_drake.analysis import (
    LoopSpec,
    k_max,
    k_max_table,
    loop_spec_from_scenario,
    sinusoid_error_amplitude,
    sinusoid_error_amplitude_of,
    steady_state_errors,
)
from vs_drake.figures.paper_panels import LINE_STYLES, plt, save_figure
from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate
from vs_drake.simulated_stability import simulated_gain_limit

__all__ = ["run"]

TH = 0.04  # s, T_h of every panel
DELAYS = np.arange(16)
RATIOS = np.arange(1, 51)
SCHEMES = ("proposed", "corke", "corke_predictive", "pd")
PD_KD = 0.5  # the pd curves use K_d = 0.5 (with K_d = 0 they equal the proposed scheme's)
OMEGA = math.pi / 2  # rad/s, the sinusoids of Figs. 5 and 6d
PAPER_LIMIT_TOLERANCE = 5e-4  # the paper gives 0.618 to three digits
SIMULATION_TOLERANCE = 0.005  # K_max against the simulated limit
AMPLITUDE_TOLERANCE = 0.01  # sinusoid amplitude against the simulated one

# (panel, scheme, robot, d, n) of the simulated limits; the first only in quick mode.
SIMULATED_POINTS = (
    ("d", "corke", "integrator", 2, 1),
    ("d", "corke", "integrator", 6, 1),
    ("d", "proposed", "integrator", 2, 1),
    ("n", "proposed", "transfer_function", 2, 2),
    ("n", "proposed", "transfer_function", 2, 10),
    ("n", "corke", "transfer_function", 2, 5),
)


def run(out_dir: Path, quick: bool = False) -> list[dict]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = _paper_limit_rows() + _fig6_rows() + _proposition_rows() + _ideal_framework_rows()
    points = SIMULATED_POINTS[:1] if quick else SIMULATED_POINTS
    simulated, simulated_rows = _simulated_limits(points, samples=400 if quick else 600)
    amplitudes, amplitude_rows = _simulated_amplitudes(("fig6d",) if quick else ("fig5a", "fig6d"))
    _plot(out_dir / "stability.png", simulated, amplitudes)
    return rows + simulated_rows + amplitude_rows


# -- claims ---------------------------------------------------------------------------
def _row(panel, scheme, scenario, verdict, claim, reproduced, max_error="") -> dict:
    row = {
        "figure": "stability",
        "panel": panel,
        "scheme": scheme,
        "scenario": scenario,
        "verdict": verdict,
        "growth_ratio": "",
        "max_abs_error_last_5s": max_error,
        "diverged_at": "",
        "claim": claim,
        "reproduced": "yes" if reproduced else "no",
    }
    _report(row)
    return row


def _report(row: dict) -> None:
    mark = "" if row["reproduced"] == "yes" else "  (claim NOT reproduced)"
    print(
        f"  stability {row['panel']:>5s} {row['scheme']:>16s}: {row['verdict']}{mark}",
        file=sys.stderr,
    )


def _paper_limit_rows() -> list[dict]:
    corke = k_max("corke", Th=TH, d=2) * TH
    proposed = k_max("proposed", Th=TH, d=2) * TH
    return [
        _row(
            "5c",
            "corke",
            "fig5c",
            f"K_max·T_h = {corke:.6f}",
            "discrete kinematic framework, d = 2: stable iff K·T_h < 0.618 (Fig. 5c)",
            abs(corke - 0.618) <= PAPER_LIMIT_TOLERANCE,
        ),
        _row(
            "5d",
            "proposed",
            "fig5d",
            f"K_max·T_h = {proposed:.6f}",
            "discrete kinematic framework, d = 2: stable iff K·T_h < 2 (Eq. 32)",
            abs(proposed - 2.0) <= 1e-9,
        ),
    ]


def _fig6_rows() -> list[dict]:
    """Fig. 6a–c's verdicts at K = 0.4/T_h from the spectral radius."""
    expected = {
        ("a", "proposed"): False,
        ("a", "corke"): False,
        ("b", "proposed"): True,
        ("b", "corke"): False,
        ("c", "proposed"): True,
        ("c", "corke"): True,
    }
    rows = []
    for (panel, scheme), stable in expected.items():
        scenario = load_scenario(f"fig6{panel}", [f"scheme={scheme}"])
        spec = loop_spec_from_scenario(scenario)
        radius = spec.spectral_radius(scenario.K[0])
        verdict = "stable" if radius < 1 else "unstable"
        rows.append(
            _row(
                f"6{panel}",
                scheme,
                f"fig6{panel}",
                f"{verdict}: spectral radius {radius:.6f} at K·T_h = 0.4, n = {spec.n}",
                f"{'stable' if stable else 'unstable'} (Fig. 6{panel}), from the closed-loop poles",
                (radius < 1) == stable,
            )
        )
    return rows


def _proposition_rows() -> list[dict]:
    """Props. 2–4 from the final-value theorem, Eq. (35), n = 10, K = 0.4/T_h, d = 2."""
    loop = dict(K=0.4 / TH, Th=TH, d=2, n=10, robot="transfer_function")
    proposed = steady_state_errors("proposed", **loop)
    corke = steady_state_errors("corke", **loop)
    pd = steady_state_errors("pd", **loop)

    def describe(errors):
        return "; ".join(
            f"{source}: " + ", ".join(f"{k[:3]} {_fmt(v)}" for k, v in values.items())
            for source, values in (("x_t", errors.target), ("Δx_Ref", errors.dx_ref))
        )

    return [
        _row(
            "P2",
            "proposed",
            "fig6c",
            describe(proposed),
            "e(∞) = 0 iff ẍ_rRef = 0: null position and velocity errors, not"
            " acceleration (Prop. 2)",
            proposed.null("target", "velocity")
            and proposed.null("dx_ref", "velocity")
            and not proposed.null("target", "acceleration"),
        ),
        _row(
            "P3",
            "corke",
            "fig6c",
            describe(corke),
            "e(∞) = 0 iff Δẋ_Ref = 0 and ẍ_t = 0 (Prop. 3)",
            corke.null("target", "velocity")
            and not corke.null("target", "acceleration")
            and corke.null("dx_ref", "position")
            and not corke.null("dx_ref", "velocity"),
        ),
        _row(
            "P4",
            "pd",
            "fig6c",
            describe(pd),
            "e(∞) = 0 iff ẋ_rRef = 0 (Prop. 4)",
            pd.null("target", "position") and not pd.null("target", "velocity"),
        ),
    ]


def _fmt(value) -> str:
    return "0" if value == 0 else f"{value:.4g}"


def _ideal_framework_rows() -> list[dict]:
    """Eqs. (29), (31): F2 = 0 in the discrete ideal framework; the block diagram disagrees."""
    rows = []
    for scheme, equation in (("proposed", "29"), ("corke_predictive", "31")):
        gain = sinusoid_error_amplitude(scheme, K=1.0, Th=TH, d=2, omega_rad_s=OMEGA)
        rows.append(
            _row(
                f"Eq{equation}",
                scheme,
                "fig5a",
                f"|F2(e^(jωT_h))| = {gain:.4g} at ω = π/2 rad/s, K = 1: Der(z)·Int(z) = 1/z, not 1",
                f"F2 = 0 in the discrete ideal framework (Eq. {equation})",
                gain < 1e-9,
            )
        )
    return rows


# -- simulation -----------------------------------------------------------------------
def _simulated_limits(points, *, samples: int):
    """Bisection on the Drake diagram around each analytic limit; returns points and rows."""
    results, rows = [], []
    for panel, scheme, robot, d, n in points:
        scenario = load_scenario(
            None, [f"scheme={scheme}", f"robot={robot}", f"d={d}", f"n={n}", f"Th={TH}"]
        )
        analytic = k_max(scheme, Th=TH, d=d, n=n, robot=robot)
        # Start 3 % below the analytic value so that neither end of the bracket is it.
        limit = simulated_gain_limit(
            scenario, k_guess=0.97 * analytic, bracket_factor=1.05, rel_tol=2e-3, samples=samples
        )
        difference = limit.estimate / analytic - 1
        results.append((panel, scheme, d if panel == "d" else n, limit.estimate * TH))
        rows.append(
            _row(
                f"{panel}={d if panel == 'd' else n}",
                scheme,
                f"{robot}, d = {d}, n = {n}",
                f"simulated K·T_h in [{limit.low * TH:.5f}, {limit.high * TH:.5f}],"
                f" analytic {analytic * TH:.5f} ({difference * 100:+.2f} %, {limit.runs} runs)",
                "analytic K_max within 0.5 % of the simulated limit",
                abs(difference) <= SIMULATION_TOLERANCE,
            )
        )
    return results, rows


def _simulated_amplitudes(names):
    """Steady-state error amplitude at ω = π/2: simulation against A·|F2(e^{jωT_h})|."""
    results, rows = [], []
    for name in names:
        for scheme in ("proposed", "corke"):
            scenario = load_scenario(name, [f"scheme={scheme}"])
            result = simulate(scenario)
            simulated = result.error_amplitude(OMEGA, last_s=4.0)
            analytic = sinusoid_error_amplitude_of(
                loop_spec_from_scenario(scenario),
                scenario.K[0],
                omega_rad_s=OMEGA,
                target_amplitude_m=2.0,
            )
            difference = simulated / analytic - 1
            results.append((name, scheme, simulated / 2.0))
            rows.append(
                _row(
                    name[3:],
                    scheme,
                    name,
                    f"error amplitude: simulated {simulated:.6f} m, 2·|F2| = {analytic:.6f} m"
                    f" ({difference * 100:+.3f} %)",
                    "steady-state error amplitude on 2 sin/cos(πt/2) equals 2·|F2(e^(jωT_h))|"
                    " within 1 %",
                    abs(difference) <= AMPLITUDE_TOLERANCE,
                    max_error=result.max_abs_error(5.0),
                )
            )
    return results, rows


# -- plot -------------------------------------------------------------------------------
def _plot(path: Path, simulated, amplitudes) -> None:
    fig = plt.figure(figsize=(15, 5.6))
    grid = fig.add_gridspec(2, 3, height_ratios=(2, 1))
    by_delay, by_ratio = fig.add_subplot(grid[:, 0]), fig.add_subplot(grid[:, 1])
    bode = fig.add_subplot(grid[0, 2])
    phase = fig.add_subplot(grid[1, 2], sharex=bode)
    for scheme in SCHEMES:
        style = dict(LINE_STYLES[scheme])
        kd = PD_KD if scheme == "pd" else 0.0
        if scheme == "pd":
            style["label"] = f"{style['label']}, K_d = {PD_KD}"
        limits = k_max_table(scheme, Th=TH, d=DELAYS, n=1, Kd=kd)
        by_delay.plot(DELAYS, limits * TH, marker=".", **style)
        limits = k_max_table(scheme, Th=TH, d=2, n=RATIOS, robot="transfer_function", Kd=kd)
        by_ratio.plot(RATIOS, limits * TH, **style)
    by_ratio.axhline(0.4, color="grey", linewidth=0.8, linestyle="--", label="K·T_h = 0.4 (Eq. 33)")
    for panel, _, x, limit in simulated:
        axis = by_delay if panel == "d" else by_ratio
        axis.plot(x, limit, "o", markersize=8, markerfacecolor="none", color="black")
    by_delay.plot([], [], "o", markerfacecolor="none", color="black", label="simulated (Drake)")
    by_delay.set(xlabel="camera delay d (samples)", ylabel="K_max·T_h", yscale="log")
    by_delay.set_title("discrete kinematic framework, R(z) = Int(z)", fontsize=9)
    by_ratio.set(xlabel="n = T_h/T_s", ylabel="K_max·T_h")
    by_ratio.set_title("Eq. (35) low level, d = 2", fontsize=9)

    omega = np.geomspace(0.05, math.pi / TH, 400)
    z = np.exp(1j * omega * TH)
    frameworks = (("fig5a", "integrator", 1, 1.0), ("fig6d", "transfer_function", 10, 10.0))
    for name, robot, n, K in frameworks:
        for scheme in ("proposed", "corke"):
            num, den = LoopSpec(scheme, TH, 2, n, robot).error_polynomials(K)["target"]
            style = dict(LINE_STYLES[scheme])
            style["label"] = f"{scheme}, {name[3:]}: {robot}, K = {K:g}"
            style["linewidth"] = 2.0 if robot == "integrator" else 1.0
            response = np.polyval(num, z) / np.polyval(den, z)
            bode.loglog(omega, np.abs(response), **style)
            phase.semilogx(omega, np.degrees(np.unwrap(np.angle(response))), **style)
    for _, _, gain in amplitudes:
        bode.loglog(OMEGA, gain, "o", markerfacecolor="none", color="black", markersize=8)
    bode.plot([], [], "o", markerfacecolor="none", color="black", label="simulated amplitude / 2 m")
    bode.set(ylabel="|F2(e^(jωT_h))| = |e| / |x_t|")
    bode.set_title("Bode plot of F2 (target to error), d = 2", fontsize=9)
    phase.set(xlabel="ω (rad/s), up to π/T_h", ylabel="phase (deg)")
    phase.grid(True, which="both", linewidth=0.3)
    for axis in (by_delay, by_ratio, bode):
        axis.grid(True, which="both", linewidth=0.3)
        axis.legend(fontsize=7, loc="best")
    fig.suptitle("Stability limits and error response, T_h = 0.04 s (Section 3)", fontsize=10)
    save_figure(fig, path)
