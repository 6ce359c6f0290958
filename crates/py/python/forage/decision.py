"""The decision maths of MODEL.md §2.3-2.5 over numpy arrays, computed by forage-decision
(the same Rust functions the robots use): Eq. 14 learning, Eq. 17's P?, Eq. 18-19's P_g, Eq. 20's
M, m-agu's closed form, the rescaled G, and each strategy's P? and give-up under both
readings of `decision.give_up.draw`. Inputs broadcast like numpy's; a 0-d result is a float.
Defaults come from `DecisionParams` (`DEFAULTS`)."""

from __future__ import annotations

import copy
import numbers
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import numpy as np

from . import _native
from ._args import text as _text
from ._errors import ForageError as _ForageError

FloatOrArray = Union[float, "np.ndarray"]
"""A result: a float for scalar inputs, else a numpy array of their broadcast shape."""


def refusal(message: str, key: str, allowed=()) -> _ForageError:
    """A refused keyword value (`origin` "option")."""
    return _ForageError(message, key, allowed, "option")


#: `DecisionParams::default()`: alpha, s, give_up {k, o, draw}, m_2011, m_sgu,
#: threshold_factor, greedy_eps, oracle_crossover_delay, initial.
DEFAULTS: Dict[str, Any] = _native.decision_defaults()

TASKS = ("PS", "DC", "PC", "DN", "S", "H")

#: The allowed values of each input, as `DecisionParams::validate` and MODEL.md §2.3-2.5 give
#: them: (rule, test on a float array). Times are steps (finite, >= 0), probabilities in
#: [0, 1]. `oracle_crossover_delay` must be finite here (DecisionParams allows inf, but the
#: parameters cross to Rust as JSON, which has no infinity).
_TIME = ("a finite number >= 0 (steps)", lambda a: np.isfinite(a) & (a >= 0))
_RULES: Dict[str, Tuple[str, Callable]] = {
    "alpha": ("a number in (0, 1]", lambda a: (a > 0) & (a <= 1)),
    "s": ("a finite number < 0", lambda a: np.isfinite(a) & (a < 0)),
    "k": ("a finite number < 0", lambda a: np.isfinite(a) & (a < 0)),
    "o": ("a finite number < 0", lambda a: np.isfinite(a) & (a < 0)),
    "m": ("a finite number >= 0", lambda a: np.isfinite(a) & (a >= 0)),
    "m_2011": ("a finite number >= 0", lambda a: np.isfinite(a) & (a >= 0)),
    "m_sgu": ("a finite number >= 0", lambda a: np.isfinite(a) & (a >= 0)),
    "threshold_factor": ("a finite number > 0", lambda a: np.isfinite(a) & (a > 0)),
    "greedy_eps": ("a number in [0, 1]", lambda a: (a >= 0) & (a <= 1)),
    "oracle_crossover_delay": ("a finite number >= 0 (steps)",
                               lambda a: np.isfinite(a) & (a >= 0)),
    "p_t": ("a probability in [0, 1]", lambda a: (a >= 0) & (a <= 1)),
    "p_0": ("a probability in [0, 1]", lambda a: (a >= 0) & (a <= 1)),
}


def _array(key: str, v: Any, scalar: bool = False) -> np.ndarray:
    """`v` (a number or, unless `scalar`, a numeric array-like) as a float array, checked
    against the rule of `key` (a time by default); a refused value raises `ForageError` naming
    `key`."""
    words, ok = _RULES.get(key, _TIME)
    rule = words if scalar else f"{words}, or an array of them"

    def refuse(what: str) -> _ForageError:
        return refusal(f"{key}: {what} (allowed: {rule})", key, [rule])

    if isinstance(v, (str, bytes, bool, np.bool_)) or v is None:
        raise refuse(f"{_short(v)} is not a number")
    try:
        a = np.asarray(v)
    except (ValueError, TypeError, OverflowError):
        raise refuse(f"{_short(v)} is not a number or an array of numbers") from None
    if a.dtype.kind == "O":
        # Python ints too large for int64, or a mix of types: numbers only.
        if not all(isinstance(x, numbers.Real) and not isinstance(x, (bool, np.bool_))
                   for x in a.ravel()):
            raise refuse(f"{_short(v)} is not a number or an array of numbers")
        try:
            a = a.astype(float)
        except (ValueError, TypeError, OverflowError):
            raise refuse(f"{_short(v)} is too large") from None
    if a.dtype.kind not in "iuf":
        raise refuse(f"{_short(v)} is not a number or an array of numbers")
    a = a.astype(float)
    good = ok(a)
    if not np.all(good):
        bad = a[~good] if a.ndim else a
        raise refuse(f"{float(np.ravel(bad)[0])!r} is out of range")
    return a


def _short(v: Any) -> str:
    r = repr(v)
    return r if len(r) <= 60 else r[:57] + "..."


def _broadcast(named: List[Tuple[str, np.ndarray]]) -> List[np.ndarray]:
    """The arrays broadcast together; a shape that does not fit names its keyword."""
    shape: Tuple[int, ...] = ()
    for key, a in named:
        try:
            shape = np.broadcast_shapes(shape, a.shape)
        except ValueError:
            raise refusal(f"{key}: shape {a.shape} does not broadcast with the other "
                              f"inputs' {shape}", key, ["an array that broadcasts with the "
                                                        "other inputs"]) from None
    return [np.broadcast_to(a, shape) for _, a in named]


def _vec(fn: Callable, **inputs: Any):
    b = _broadcast([(k, _array(k, v)) for k, v in inputs.items()])
    shape = b[0].shape
    out = np.asarray(fn(*[x.ravel().tolist() for x in b]), dtype=float).reshape(shape)
    return float(out) if out.ndim == 0 else out


def _or(v: Optional[float], default: float) -> float:
    return default if v is None else v


def learn(old, measured, alpha=None) -> FloatOrArray:
    """Eq. 14: `(1 - alpha) * old + alpha * measured`.

    Parameters
    ----------
    old, measured : float or array_like
        Times (finite, >= 0).
    alpha : float or array_like, optional
        The learning rate in (0, 1] (default 0.6).

    Returns
    -------
    float or numpy.ndarray
        A float for scalar inputs, else an array of the inputs' broadcast shape.

    Raises
    ------
    ForageError
        An input out of its range (NaN, a negative time, a probability outside [0, 1]), naming it.

    Examples
    --------
    >>> forage.decision.learn(100.0, 200.0)
    160.0
    """
    return _vec(_native.learn, old=old, measured=measured, alpha=_or(alpha, DEFAULTS["alpha"]))


def partition_probability(t_phi_sum, t_big_phi, s=None) -> FloatOrArray:
    """Eq. 17: P?, the probability of partitioning.

    Parameters
    ----------
    t_phi_sum : float or array_like
        A = t_phi1 + t_phi2 (partitioning's cost).
    t_big_phi : float or array_like
        B = t_Phi (the path's cost).
    s : float or array_like, optional
        The steepness S < 0 (default -2.5): 1/(1+exp(S (B/A - 1))) if B > A, else
        1/(1+exp(S (1 - A/B))).

    Returns
    -------
    float or numpy.ndarray
        A float for scalar inputs, else an array of the inputs' broadcast shape.

    Raises
    ------
    ForageError
        An input out of its range (NaN, a negative time, a probability outside [0, 1]), naming it.

    Examples
    --------
    >>> forage.decision.partition_probability(1000.0, 1000.0)
    0.5
    """
    return _vec(_native.partition_probability, t_phi_sum=t_phi_sum, t_big_phi=t_big_phi,
                s=_or(s, DEFAULTS["s"]))


def give_up_probability(t_m, t_hat, t_phi_sum, m, k=None, o=None) -> FloatOrArray:
    """Eq. 18-19: P_g = 1/(1+exp(Theta)), Theta = K (M (t_m - t_hat)/t_phi_sum + O).

    Parameters
    ----------
    t_m, t_hat : float or array_like
        The time spent and its estimate.
    t_phi_sum : float or array_like
        t_phi1 + t_phi2.
    m : float or array_like
        M (>= 0).
    k, o : float or array_like, optional
        K < 0 (default -0.6) and O < 0 (default -5).

    Returns
    -------
    float or numpy.ndarray
        A float for scalar inputs, else an array of the inputs' broadcast shape.

    Raises
    ------
    ForageError
        An input out of its range (NaN, a negative time, a probability outside [0, 1]), naming it.

    Examples
    --------
    >>> round(forage.decision.give_up_probability(100.0, 100.0, 200.0, 1.0), 4)
    0.0474
    """
    g = DEFAULTS["give_up"]
    return _vec(_native.give_up_probability, t_m=t_m, t_hat=t_hat, t_phi_sum=t_phi_sum, m=m,
                k=_or(k, g["k"]), o=_or(o, g["o"]))


def adaptive_m(t_phi_sum, t_big_phi, t_hat, o=None) -> FloatOrArray:
    """Eq. 20 as written: M = -2 O t_phi_sum / (t_Phi - 2 t_hat + 1) (no guard at the pole).

    Parameters
    ----------
    t_phi_sum, t_big_phi, t_hat : float or array_like
        t_phi1 + t_phi2, t_Phi and the cache activity's estimate.
    o : float or array_like, optional
        O < 0 (default -5).

    Returns
    -------
    float or numpy.ndarray
        A float for scalar inputs, else an array of the inputs' broadcast shape.

    Raises
    ------
    ForageError
        An input out of its range (NaN, a negative time, a probability outside [0, 1]), naming it.

    Examples
    --------
    >>> round(float(forage.decision.adaptive_m(200.0, 300.0, 50.0)), 2)
    9.95
    """
    return _vec(_native.eq20_m, t_phi_sum=t_phi_sum, t_big_phi=t_big_phi, t_hat=t_hat,
                o=_or(o, DEFAULTS["give_up"]["o"]))


def adaptive_give_up_probability(t_m, t_hat, t_big_phi, k=None, o=None) -> FloatOrArray:
    """m-agu's closed form of Eq. 18-20.

    Theta = K O (t_Phi + 1 - 2 t_m) / (t_Phi + 1 - 2 t_hat); P_g = 1 when t_hat >= (t_Phi + 1)/2.

    Parameters
    ----------
    t_m, t_hat, t_big_phi : float or array_like
        The time spent, its estimate and t_Phi.
    k, o : float or array_like, optional
        K (default -0.6) and O (default -5).

    Returns
    -------
    float or numpy.ndarray
        A float for scalar inputs, else an array of the inputs' broadcast shape.

    Raises
    ------
    ForageError
        An input out of its range (NaN, a negative time, a probability outside [0, 1]), naming it.

    Examples
    --------
    >>> forage.decision.adaptive_give_up_probability(0.0, 200.0, 300.0)
    1.0
    """
    g = DEFAULTS["give_up"]
    return _vec(_native.adaptive_give_up_probability, t_m=t_m, t_hat=t_hat,
                t_big_phi=t_big_phi, k=_or(k, g["k"]), o=_or(o, g["o"]))


def rescale(p_t, p_0) -> FloatOrArray:
    """The threshold reading's CDF: G = (P_t - P_0)/(1 - P_0), clamped to [0, 1].

    Parameters
    ----------
    p_t, p_0 : float or array_like
        Probabilities in [0, 1].

    Returns
    -------
    float or numpy.ndarray
        A float for scalar inputs, else an array of the inputs' broadcast shape.

    Raises
    ------
    ForageError
        An input out of its range (NaN, a negative time, a probability outside [0, 1]), naming it.

    Examples
    --------
    >>> forage.decision.rescale([0.0, 1.0], 0.5).tolist()
    [0.0, 1.0]
    """
    return _vec(_native.rescale, p_t=p_t, p_0=p_0)


_PARAMS = ("alpha", "s", "k", "o", "m_2011", "m_sgu", "threshold_factor", "greedy_eps",
           "oracle_crossover_delay")


def params(**overrides: Any) -> Dict[str, Any]:
    """`DEFAULTS` with overrides, as the strategies take them.

    Parameters
    ----------
    **overrides : float
        alpha, s, k, o, m_2011, m_sgu, threshold_factor, greedy_eps, oracle_crossover_delay, in
        the ranges of `DecisionParams::validate`.

    Returns
    -------
    dict
        The parameters.

    Raises
    ------
    ForageError
        An unknown name or a value out of its range.

    Examples
    --------
    >>> forage.decision.params(alpha=0.5)["alpha"]
    0.5
    """
    p = copy.deepcopy(DEFAULTS)
    for key, v in overrides.items():
        if key not in _PARAMS:
            raise refusal(f"{key}: not a decision parameter (allowed: {', '.join(_PARAMS)})",
                              key, list(_PARAMS))
        a = _array(key, v, scalar=True)
        if a.ndim != 0:
            words = _RULES[key][0]
            raise refusal(f"{key}: {_short(v)} is not one number (allowed: {words})", key,
                              [words])
        if key in ("k", "o"):
            p["give_up"][key] = float(a)
        else:
            p[key] = float(a)
    return p


def _estimates(**inputs: Any):
    b = _broadcast([(k, _array(k, v)) for k, v in inputs.items()])
    shape = b[0].shape
    est = np.stack([x.ravel() for x in b[:6]], axis=1).tolist()
    return shape, est, [x.ravel().tolist() for x in b[6:]]


def _strategy_words(strategy: Any, **names: Any) -> None:
    """The text keywords of `give_up` / `partition`: strings (their values are checked by
    forage-decision)."""
    _text("strategy", strategy)
    for k, v in names.items():
        _text(k, v)


def give_up(strategy: str, t_m, *, t_PS, t_DC, t_PC, t_DN, t_S, t_H, side: str = "DC",
            reading: str = "per-look", **overrides: Any) -> FloatOrArray:
    """A strategy's give-up at time `t_m` in a cache activity.

    Parameters
    ----------
    strategy : str
        A partition strategy.
    t_m : float or array_like
        The time spent in the activity.
    t_PS, t_DC, t_PC, t_DN, t_S, t_H : float or array_like
        The estimates (finite, >= 0).
    side : {"DC", "PC"}, default "DC"
        The cache activity.
    reading : {"per-look", "threshold"}, default "per-look"
        "per-look": the P_g a robot draws against at each look (Eq. 18-19 with the strategy's M;
        m-agu and oracle the closed form; a strategy without such a P_g its per-activity G);
        "threshold": P_g rescaled into the CDF G (one draw per activity).
    **overrides : float
        See `params`.

    Returns
    -------
    float or numpy.ndarray
        A float for scalar inputs, else an array of the inputs' broadcast shape.

    Raises
    ------
    ForageError
        An input out of its range (NaN, a negative time, a probability outside [0, 1]), naming it.

    Examples
    --------
    >>> forage.decision.give_up("m-agu", 100.0, t_PS=50, t_DC=50, t_PC=50, t_DN=50, t_S=150, t_H=150)  # doctest: +SKIP
    """
    _strategy_words(strategy, side=side, reading=reading)
    p = params(**overrides)
    shape, est, (tm,) = _estimates(t_PS=t_PS, t_DC=t_DC, t_PC=t_PC, t_DN=t_DN, t_S=t_S,
                                   t_H=t_H, t_m=t_m)
    out = np.asarray(_native.strategy_give_up(strategy, reading, side, tm, est, p),
                     dtype=float).reshape(shape)
    return float(out) if out.ndim == 0 else out


def partition(strategy: str, *, t_PS, t_DC, t_PC, t_DN, t_S, t_H, true_cache_delay=0.0,
              **overrides: Any) -> FloatOrArray:
    """A strategy's P? for the estimates.

    Parameters
    ----------
    strategy : str
        A partition strategy.
    t_PS, t_DC, t_PC, t_DN, t_S, t_H : float or array_like
        The estimates (finite, >= 0).
    true_cache_delay : float or array_like, default 0.0
        What `oracle` looks at (the true cache delay).
    **overrides : float
        See `params`.

    Returns
    -------
    float or numpy.ndarray
        A float for scalar inputs, else an array of the inputs' broadcast shape.

    Raises
    ------
    ForageError
        An input out of its range (NaN, a negative time, a probability outside [0, 1]), naming it.

    Examples
    --------
    >>> forage.decision.partition("always", t_PS=1, t_DC=1, t_PC=1, t_DN=1, t_S=1, t_H=1)
    1.0
    """
    _strategy_words(strategy)
    p = params(**overrides)
    shape, est, (d,) = _estimates(t_PS=t_PS, t_DC=t_DC, t_PC=t_PC, t_DN=t_DN, t_S=t_S,
                                  t_H=t_H, true_cache_delay=true_cache_delay)
    out = np.asarray(_native.strategy_partition_probability(strategy, est, d, p),
                     dtype=float).reshape(shape)
    return float(out) if out.ndim == 0 else out
