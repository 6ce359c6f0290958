"""The decision maths of MODEL.md §2.3-2.5 over numpy arrays, computed by forage-decision
(the same Rust functions the robots use): Eq. 14 learning, Eq. 17's P?, Eq. 18-19's P_g, Eq. 20's
M, m-agu's closed form, the rescaled G, and each strategy's P? and give-up under both
readings of `decision.give_up.draw`. Inputs broadcast like numpy's; a 0-d result is a float.
Defaults come from `DecisionParams` (`DEFAULTS`)."""

from __future__ import annotations

import copy
from typing import Any, Callable, Dict, Optional

import numpy as np

from . import _native
from ._errors import ForageError

#: `DecisionParams::default()`: alpha, s, give_up {k, o, draw}, m_2011, m_sgu,
#: threshold_factor, greedy_eps, oracle_crossover_delay, initial.
DEFAULTS: Dict[str, Any] = _native.decision_defaults()

TASKS = ("PS", "DC", "PC", "DN", "S", "H")


def _vec(fn: Callable, *arrays: Any):
    b = np.broadcast_arrays(*[np.asarray(a, dtype=float) for a in arrays])
    shape = b[0].shape
    out = np.asarray(fn(*[x.ravel().tolist() for x in b]), dtype=float).reshape(shape)
    return float(out) if out.ndim == 0 else out


def _or(v: Optional[float], default: float) -> float:
    return default if v is None else v


def learn(old, measured, alpha=None):
    """Eq. 14: `(1 - alpha) * old + alpha * measured` (alpha default 0.6)."""
    return _vec(_native.learn, old, measured, _or(alpha, DEFAULTS["alpha"]))


def partition_probability(t_phi_sum, t_big_phi, s=None):
    """Eq. 17: P? with A = t_phi1 + t_phi2 (`t_phi_sum`) and B = t_Phi (`t_big_phi`):
    1/(1+exp(S (B/A - 1))) if B > A, else 1/(1+exp(S (1 - A/B))); S default -2.5."""
    return _vec(_native.partition_probability, t_phi_sum, t_big_phi, _or(s, DEFAULTS["s"]))


def give_up_probability(t_m, t_hat, t_phi_sum, m, k=None, o=None):
    """Eq. 18-19: P_g = 1/(1+exp(Theta)), Theta = K (M (t_m - t_hat)/t_phi_sum + O);
    K default -0.6, O default -5."""
    g = DEFAULTS["give_up"]
    return _vec(_native.give_up_probability, t_m, t_hat, t_phi_sum, m, _or(k, g["k"]),
                _or(o, g["o"]))


def adaptive_m(t_phi_sum, t_big_phi, t_hat, o=None):
    """Eq. 20 as written: M = -2 O t_phi_sum / (t_Phi - 2 t_hat + 1) (no guard at the pole)."""
    return _vec(_native.eq20_m, t_phi_sum, t_big_phi, t_hat, _or(o, DEFAULTS["give_up"]["o"]))


def adaptive_give_up_probability(t_m, t_hat, t_big_phi, k=None, o=None):
    """m-agu's closed form of Eq. 18-20: Theta = K O (t_Phi + 1 - 2 t_m) / (t_Phi + 1 - 2 t_hat);
    P_g = 1 when t_hat >= (t_Phi + 1)/2."""
    g = DEFAULTS["give_up"]
    return _vec(_native.adaptive_give_up_probability, t_m, t_hat, t_big_phi, _or(k, g["k"]),
                _or(o, g["o"]))


def rescale(p_t, p_0):
    """The threshold reading's CDF: G = (P_t - P_0)/(1 - P_0), clamped to [0, 1]."""
    return _vec(_native.rescale, p_t, p_0)


_PARAMS = ("alpha", "s", "k", "o", "m_2011", "m_sgu", "threshold_factor", "greedy_eps",
           "oracle_crossover_delay")


def params(**overrides: Any) -> Dict[str, Any]:
    """`DEFAULTS` with overrides (alpha, s, k, o, m_2011, m_sgu, threshold_factor, greedy_eps,
    oracle_crossover_delay), as the strategies take them."""
    p = copy.deepcopy(DEFAULTS)
    for key, v in overrides.items():
        if key not in _PARAMS:
            raise ForageError(f"{key}: not a decision parameter (allowed: {', '.join(_PARAMS)})",
                              key, list(_PARAMS))
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ForageError(f"{key}: {v!r} is not a number", key, ["a number"])
        if key in ("k", "o"):
            p["give_up"][key] = float(v)
        else:
            p[key] = float(v)
    return p


def _estimates(t_PS, t_DC, t_PC, t_DN, t_S, t_H, *more):
    b = np.broadcast_arrays(*[np.asarray(a, dtype=float) for a in (t_PS, t_DC, t_PC, t_DN, t_S,
                                                                   t_H) + more])
    shape = b[0].shape
    est = np.stack([x.ravel() for x in b[:6]], axis=1).tolist()
    return shape, est, [x.ravel().tolist() for x in b[6:]]


def give_up(strategy: str, t_m, *, t_PS, t_DC, t_PC, t_DN, t_S, t_H, side: str = "DC",
            reading: str = "per-look", **overrides: Any):
    """A strategy's give-up at time `t_m` in a cache activity (`side` "DC" or "PC") for the
    estimates t_PS ... t_H. `reading` "per-look" (the default draw): the P_g a robot draws
    against at each look (Eq. 18-19 with the strategy's M; m-agu and oracle the closed form);
    for a strategy without such a P_g (always, never, m-2013, greedy) its per-activity G.
    "threshold": P_g rescaled into the CDF G (one draw per activity). Overrides: see `params`."""
    shape, est, (tm,) = _estimates(t_PS, t_DC, t_PC, t_DN, t_S, t_H, t_m)
    out = np.asarray(_native.strategy_give_up(strategy, reading, side, tm, est,
                                              params(**overrides)), dtype=float).reshape(shape)
    return float(out) if out.ndim == 0 else out


def partition(strategy: str, *, t_PS, t_DC, t_PC, t_DN, t_S, t_H, true_cache_delay=0.0,
              **overrides: Any):
    """A strategy's P? for the estimates (the oracle also looks at `true_cache_delay`)."""
    shape, est, (d,) = _estimates(t_PS, t_DC, t_PC, t_DN, t_S, t_H, true_cache_delay)
    out = np.asarray(_native.strategy_partition_probability(strategy, est, d,
                                                            params(**overrides)),
                     dtype=float).reshape(shape)
    return float(out) if out.ndim == 0 else out
