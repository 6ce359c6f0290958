"""`forage.decision` against hand-computed points of Eq. 14, 17, 18-19 and 20 and against the
Rust unit tests' values; each strategy's give-up under both readings."""

import math

import numpy as np
import pytest

import forage
from forage import decision as d


def logistic(theta):
    return 1.0 / (1.0 + math.exp(theta))


def test_defaults_come_from_decision_params():
    assert d.DEFAULTS["alpha"] == 0.6 and d.DEFAULTS["s"] == -2.5
    assert d.DEFAULTS["give_up"] == {"k": -0.6, "o": -5.0, "draw": "per-look"}
    assert d.DEFAULTS["m_2011"] == 1.0 and d.DEFAULTS["m_sgu"] == 5.0
    assert d.DEFAULTS["threshold_factor"] == 3.0


def test_eq14_learning():
    assert d.learn(100.0, 200.0) == pytest.approx(0.4 * 100 + 0.6 * 200)
    out = d.learn(np.array([[100.0], [300.0]]), np.array([200.0, 0.0]), alpha=0.5)
    assert out.shape == (2, 2)
    assert out.tolist() == [[150.0, 50.0], [250.0, 150.0]]


def test_eq17_hand_computed_and_rust_values():
    # A = 1000, B = 2000: 1 / (1 + e^-2.5); the Rust test's 0.9241418199787566.
    assert d.partition_probability(1000, 2000) == pytest.approx(logistic(-2.5), abs=1e-15)
    assert d.partition_probability(1000, 2000) == pytest.approx(0.924_141_819_978_756_6, abs=1e-12)
    assert d.partition_probability(2000, 1000) == pytest.approx(0.075_858_180_021_243_55, abs=1e-12)
    assert d.partition_probability(1000, 1500) == pytest.approx(0.777_299_861_174_691_1, abs=1e-12)
    assert d.partition_probability(1234, 1234) == 0.5
    # Guards of partition.rs: a free option, both free.
    assert d.partition_probability([0, 1000, 0], [1000, 0, 0]).tolist() == [1.0, 0.0, 0.5]
    # Vectorised over a grid of ratios: monotone in B/A.
    p = d.partition_probability(1000, np.linspace(500, 3000, 26))
    assert p.shape == (26,) and (np.diff(p) > 0).all()


def test_eq18_19_hand_computed_and_rust_values():
    # t_M = t_hat: Theta = K O = 3 for every M.
    for m in (0.0, 1.0, 5.0, 17.0):
        assert d.give_up_probability(300, 300, 1000, m) == pytest.approx(logistic(3.0), abs=1e-15)
    assert d.give_up_probability(300, 300, 1000, 1) == pytest.approx(0.047_425_873_177_566_78, abs=1e-12)
    # M = 5, t_m = 500: Theta = -0.6 (5 * 0.2 - 5) = 2.4 (give_up/tests.rs).
    assert d.give_up_probability(500, 300, 1000, 5) == pytest.approx(0.083_172_696_493_922_38, abs=1e-12)
    assert d.give_up_probability(1300, 300, 1000, 5) == pytest.approx(0.5, abs=1e-12)
    # m-2011 at t_M = 0: Theta = -0.6 (-0.3 - 5) = 3.18.
    assert d.give_up_probability(0, 300, 1000, 1) == pytest.approx(logistic(3.18), abs=1e-15)
    # Nondecreasing in t_M.
    p = d.give_up_probability(np.arange(0, 5000, 50), 300, 1000, 1)
    assert (np.diff(p) >= 0).all()


def test_eq20_and_m_agu_closed_form():
    # M = -2 O t_phi_sum / (t_Phi - 2 t_hat + 1) = 10 * 1000 / 1401.
    assert d.adaptive_m(1000, 2000, 300) == pytest.approx(10_000 / 1401)
    # The closed form is Eq. 18-19 with Eq. 20's M substituted, where the denominator is > 0.
    t = np.linspace(0, 3000, 31)
    m = d.adaptive_m(1000, 2000, 300)
    assert np.allclose(d.adaptive_give_up_probability(t, 300, 2000),
                       d.give_up_probability(t, 300, 1000, m), atol=1e-12)
    # Median at (t_Phi + 1) / 2; past the pole the robot leaves at once.
    assert d.adaptive_give_up_probability(1000.5, 300, 2000) == pytest.approx(0.5)
    assert d.adaptive_give_up_probability(0, 1200, 2000) == 1.0


EST = dict(t_PS=200.0, t_DC=200.0, t_PC=300.0, t_DN=300.0, t_S=800.0, t_H=1200.0)


def test_each_strategy_under_both_readings():
    t_phi_sum, t_big_phi = 1000.0, 2000.0
    t = np.array([0.0, 200.0, 1000.0, 5200.0])
    # m-2011: per-look is Eq. 18-19 with M = 1; threshold its rescaled G.
    per = d.give_up("m-2011", t, **EST)
    assert np.allclose(per, d.give_up_probability(t, 200, t_phi_sum, 1.0), atol=1e-15)
    thr = d.give_up("m-2011", t, **EST, reading="threshold")
    p0 = d.give_up_probability(0, 200, t_phi_sum, 1.0)
    assert np.allclose(thr, d.rescale(per, p0), atol=1e-15)
    assert thr[0] == 0.0
    # Threshold reading: m-2011 gives up at the median when t_M - t_hat = 5 (t_phi1 + t_phi2).
    assert d.give_up_probability(200 + 5 * t_phi_sum, 200, t_phi_sum, 1.0) == pytest.approx(0.5)
    # m-sgu: M = 5; the picking side uses t_PC.
    assert d.give_up("m-sgu", 700.0, **EST, side="PC") == pytest.approx(
        d.give_up_probability(700, 300, t_phi_sum, 5.0), abs=1e-15)
    # m-agu and oracle: the closed form.
    for s in ("m-agu", "oracle"):
        assert np.allclose(d.give_up(s, t, **EST), d.adaptive_give_up_probability(t, 200, t_big_phi))
    # m-2013 and greedy: the threshold t_M > 3 t_phi1 (= 1200), the same under both readings.
    for s in ("m-2013", "greedy"):
        for reading in ("per-look", "threshold"):
            assert d.give_up(s, [1200.0, 1200.5], **EST, reading=reading).tolist() == [0.0, 1.0]
    assert d.give_up("always", 1e9, **EST) == 0.0
    # Overrides reach the strategy.
    assert d.give_up("m-2011", 0.0, **EST, m_2011=5.0) == pytest.approx(
        d.give_up_probability(0, 200, t_phi_sum, 5.0))


def test_strategies_p_partition():
    p = d.partition("m-agu", **EST)
    assert p == pytest.approx(d.partition_probability(1000, 2000))
    assert d.partition("always", **EST) == 1.0 and d.partition("never", **EST) == 0.0
    assert d.partition("oracle", **EST, true_cache_delay=[10, 1000]).tolist() == [1.0, 0.0]


def test_bad_arguments_name_their_keyword():
    for call, key in [
        (lambda: d.give_up("fastest", 0.0, **EST), "strategy"),
        (lambda: d.give_up("m-agu", 0.0, **EST, reading="sometimes"), "reading"),
        (lambda: d.give_up("m-agu", 0.0, **EST, side="XX"), "side"),
        (lambda: d.give_up("m-agu", 0.0, **EST, kk=1.0), "kk"),
        (lambda: d.give_up("m-agu", 0.0, **EST, k=0.5), "k"),
        (lambda: d.partition("m-agu", **EST, alpha=2.0), "alpha"),
    ]:
        with pytest.raises(forage.ForageError) as e:
            call()
        assert e.value.key == key, (key, e.value)
        assert str(e.value).startswith(key), str(e.value)
