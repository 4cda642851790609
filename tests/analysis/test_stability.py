"""K_max, poles and spectral radius: the paper's limits, closed forms, and the definition.

The definition is checked with an algorithm of its own: the spectral radius from
numpy's polynomial roots, scanned over gains below K_max and just above it.
"""

import math

import control
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from vs_drake.analysis import (
    closed_loop_poles,
    gain_loop_tf,
    k_max,
    k_max_table,
    spectral_radius,
)
from vs_drake.analysis.stability import k_max_of_polynomials

TH = 0.04


def test_paper_limits_at_d_2():
    """Eq. (32): K·T_h < 2 for the proposed scheme; Fig. 5c: K·T_h < 0.618 for Corke's."""
    assert k_max("proposed", Th=TH, d=2) * TH == pytest.approx(2.0, rel=1e-12)
    assert k_max("corke", Th=TH, d=2) * TH == pytest.approx(0.618, abs=5e-4)
    assert k_max("corke", Th=TH, d=2) == pytest.approx(15.46, abs=0.01)  # Fig. 5c's K


@pytest.mark.parametrize("d", range(16))
def test_corke_discrete_kinematic_limit_in_closed_form(d):
    """z^d (z − 1) + K T_h = 0 meets |z| = 1 first at θ = π/(2d + 1): K T_h = 2 sin(π/(4d + 2))."""
    expected = 2 * math.sin(math.pi / (4 * d + 2))
    assert k_max("corke", Th=TH, d=d) * TH == pytest.approx(expected, rel=1e-10)
    assert k_max("corke_predictive", Th=TH, d=d) * TH == pytest.approx(expected, rel=1e-10)


@pytest.mark.parametrize("d", [0, 2, 9])
def test_proposed_limit_does_not_depend_on_the_delay_or_camera_gain(d):
    """With the perfect predictor the proposed loop is 1 + K·Int(z): pole 1 − K T_h."""
    assert k_max("proposed", Th=TH, d=d, kv=0.5) * TH == pytest.approx(2.0, rel=1e-12)
    np.testing.assert_allclose(closed_loop_poles("proposed", K=10, Th=TH, d=d), [0.6])


@pytest.mark.parametrize("Kd", [0.0, 0.25, 0.6])
def test_pd_limit_in_closed_form(Kd):
    """z² + (K T_h + K_d − 1) z − K_d: Jury gives K T_h < 2 (1 − K_d) for 0 <= K_d < 1."""
    assert k_max("pd", Th=TH, d=2, Kd=Kd) * TH == pytest.approx(2 * (1 - Kd), rel=1e-10)


def test_no_stable_gain_gives_zero():
    assert k_max("pd", Th=TH, d=2, Kd=1.5) == 0.0  # a pole at −K_d outside the circle
    assert k_max("corke", Th=TH, d=2, kv=-1.0) == 0.0  # positive feedback


def test_no_upper_limit_gives_infinity():
    # P(z; K) = (z − 0.5) + K (0.1 z + 0.02): the root tends to −0.2 as K grows.
    assert k_max_of_polynomials([(np.array([1.0, -0.5]), np.array([0.1, 0.02]))])[0] == math.inf


CASES = [
    # scheme, robot, d, n, Kd, kv
    ("proposed", "transfer_function", 2, 1, 0.0, 1.0),
    ("proposed", "transfer_function", 2, 9, 0.0, 1.0),
    ("proposed", "transfer_function", 4, 37, 0.0, 1.0),
    ("corke", "transfer_function", 2, 2, 0.0, 1.0),
    ("corke", "transfer_function", 7, 10, 0.0, 1.0),
    ("corke", "integrator", 3, 1, 0.0, 0.6),
    ("corke", "transfer_function", 2, 5, 0.0, 1.4),
    ("corke_predictive", "transfer_function", 12, 3, 0.0, 1.0),
    ("pd", "transfer_function", 1, 4, 0.4, 1.0),
    ("pd", "integrator", 0, 1, 0.9, 1.0),
]


@pytest.mark.parametrize("scheme,robot,d,n,Kd,kv", CASES)
def test_k_max_is_the_first_gain_where_the_spectral_radius_reaches_one(scheme, robot, d, n, Kd, kv):
    loop = dict(Th=TH, d=d, n=n, robot=robot, Kd=Kd, kv=kv)
    limit = k_max(scheme, **loop)
    assert 0 < limit < math.inf
    below = limit * np.geomspace(1e-4, 1 - 1e-7, 300)
    radii = [spectral_radius(scheme, K=K, **loop) for K in below]
    assert max(radii) < 1.0
    assert spectral_radius(scheme, K=limit, **loop) == pytest.approx(1.0, abs=1e-9)
    assert spectral_radius(scheme, K=limit * (1 + 1e-6), **loop) > 1.0


# python-control warns that it falls back to its frequency-response method, and divides
# by zero at the integrator's ω = 0.
@pytest.mark.filterwarnings("ignore::UserWarning", "ignore::RuntimeWarning")
@pytest.mark.parametrize("scheme,robot,d,n,Kd,kv", CASES)
def test_k_max_is_python_control_gain_margin(scheme, robot, d, n, Kd, kv):
    """An independent algorithm: the gain margins of L(z), 1 + K·L(z) = 0.

    python-control reports the phase crossovers in 0 < ω < π/T_h (and a spurious
    one at ω = 0, the integrator); a crossing at z = −1 (ω = π/T_h) is −1/L(−1).
    """
    loop = dict(Th=TH, d=d, n=n, robot=robot, Kd=Kd, kv=kv)
    L = gain_loop_tf(scheme, **loop)
    margins, _, _, crossovers, _, _ = control.stability_margins(L, returnall=True)
    candidates = list(margins[crossovers > 0])
    at_nyquist = complex(L(-1.0))
    if at_nyquist.real < 0:
        candidates.append(-1 / at_nyquist.real)
    assert k_max(scheme, **loop) == pytest.approx(min(candidates), rel=1e-6)


def test_table_equals_the_scalar_function():
    d = np.arange(0, 16, 3)[:, None]
    n = np.array([1, 2, 5, 10, 40])
    for scheme in ("proposed", "corke", "pd"):
        table = k_max_table(scheme, Th=TH, d=d, n=n, robot="transfer_function", Kd=0.2)
        assert table.shape == (d.size, n.size)
        for i, d_value in enumerate(d[:, 0]):
            for j, n_value in enumerate(n):
                scalar = k_max(
                    scheme, Th=TH, d=int(d_value), n=int(n_value), robot="transfer_function", Kd=0.2
                )
                assert table[i, j] == pytest.approx(scalar, rel=1e-12)


def test_fig6_verdicts_at_the_gain_of_eq_33():
    """K = 0.4/T_h: n = 1 both unstable; n = 2 only Corke's; n = 10 both stable (Fig. 6)."""
    K = 0.4 / TH

    def stable(scheme, n):
        return spectral_radius(scheme, K=K, Th=TH, d=2, n=n, robot="transfer_function") < 1

    assert not stable("proposed", 1) and not stable("corke", 1)
    assert stable("proposed", 2) and not stable("corke", 2)
    assert stable("proposed", 10) and stable("corke", 10)


def test_poles_are_sorted_by_modulus():
    poles = closed_loop_poles("corke", K=10, Th=TH, d=3, n=4, robot="transfer_function")
    assert poles.size == 3 + 3  # robot (z − 1)D_n(z) and z^d; no Der in Corke's loop at k_v = 1
    assert np.all(np.diff(np.abs(poles)) <= 1e-12)


def test_bad_arguments_are_rejected():
    with pytest.raises(ValueError, match="scheme must be one of"):
        k_max("smith", Th=TH, d=2)
    with pytest.raises(ValueError, match="Th must be a finite number > 0, got -1"):
        k_max("corke", Th=-1, d=2)
    with pytest.raises(ValueError, match=r"d must be an integer in \[0, 10000\], got 2.0"):
        k_max_table("corke", Th=TH, d=np.array([2.0]))
    with pytest.raises(ValueError, match="K must be a finite number >= 0"):
        spectral_radius("corke", K=-1.0, Th=TH, d=2)


@settings(max_examples=60)
# Found by this test in CI (the colleague roots lost digits to round-off coefficients
# of the characteristic polynomial: a crossing missed, K_max = 0 or off by 1e-6).
@example("proposed", "transfer_function", 0, 9, 1.0, 0.0, [0.0, 0.0, 0.03125])
@example("proposed", "transfer_function", 0, 9, 1.0, 0.0, [0.0, 0.0, 0.046875])
@example("proposed", "transfer_function", 0, 9, 1.0, 0.0, [0.0, 0.0390625, 0.0390625])
@given(
    scheme=st.sampled_from(["proposed", "corke", "corke_predictive", "pd"]),
    robot=st.sampled_from(["integrator", "transfer_function"]),
    d=st.integers(0, 15),
    n=st.integers(1, 60),
    kv=st.floats(0.3, 1.7),
    Kd=st.floats(0.0, 1.2),
    poles=st.lists(st.floats(-0.9, 0.9), min_size=0, max_size=3),
)
def test_fuzz_k_max_meets_its_definition(scheme, robot, d, n, kv, Kd, poles):
    """Any loop, any unit-gain low level: stable on (0, K_max), a pole on |z| = 1 at K_max."""
    denominator = tuple(np.poly(poles)) if poles else (1.0,)
    gain = float(np.polyval(denominator, 1.0))
    loop = dict(
        Th=TH, d=d, n=n, robot=robot, Kd=Kd, kv=kv, numerator=(gain,), denominator=denominator
    )
    limit = k_max(scheme, **loop)
    if limit == 0.0:
        assert spectral_radius(scheme, K=1e-6, **loop) >= 1 - 1e-12
        return
    assert limit < math.inf  # R(z) is strictly proper: some pole leaves for large K
    radii = [spectral_radius(scheme, K=K, **loop) for K in limit * np.geomspace(1e-4, 1 - 1e-7, 60)]
    assert max(radii) < 1.0
    assert spectral_radius(scheme, K=limit, **loop) == pytest.approx(1.0, abs=1e-7)
