//! `forage.decision`'s native half: forage-decision's functions over equal-length arrays (the
//! Python side broadcasts numpy arrays and reshapes), and each strategy's P? and give-up under
//! both readings of `decision.give_up.draw`, with `DecisionParams`' defaults.

use forage_decision::{
    CacheSide, DecisionParams, Estimates, GiveUpCtx, GiveUpDraw, GiveUpParams, PartitionCtx,
    StrategyKind, build,
};
use pyo3::prelude::*;

use crate::errors::forage_error;
use crate::json::{from_json, to_json};

/// `DecisionParams::default()` as a dict (the defaults of every keyword of `forage.decision`).
#[pyfunction]
pub fn decision_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    from_json(
        py,
        &serde_json::to_value(DecisionParams::default()).unwrap_or_default(),
    )
}

fn decision_params(py: Python<'_>, p: &Bound<'_, PyAny>) -> PyResult<DecisionParams> {
    let p: DecisionParams = serde_json::from_value(to_json(p)?)
        .map_err(|e| forage_error(py, &format!("params: {e}"), "params", Vec::new()))?;
    p.validate().map_err(|e| {
        let key = e.key.trim_start_matches("decision.").replace('.', "_");
        forage_error(
            py,
            &format!("{key}: {e}"),
            &key,
            vec![e.allowed.to_string()],
        )
    })?;
    Ok(p)
}

/// Eq. 14, elementwise: `(1 - alpha) old + alpha measured`.
#[pyfunction]
pub fn learn(old: Vec<f64>, measured: Vec<f64>, alpha: Vec<f64>) -> Vec<f64> {
    old.iter()
        .zip(&measured)
        .zip(&alpha)
        .map(|((o, m), a)| forage_decision::learn(*o, *m, *a))
        .collect()
}

/// Eq. 17, elementwise: P? with `a = t_phi1 + t_phi2`, `b = t_Phi`, steepness `s`.
#[pyfunction]
pub fn partition_probability(a: Vec<f64>, b: Vec<f64>, s: Vec<f64>) -> Vec<f64> {
    a.iter()
        .zip(&b)
        .zip(&s)
        .map(|((a, b), s)| forage_decision::partition_probability(*a, *b, *s))
        .collect()
}

/// The give-up constants `k`, `o` with the other defaults.
fn give_up_params(k: f64, o: f64) -> GiveUpParams {
    GiveUpParams {
        k,
        o,
        ..GiveUpParams::default()
    }
}

/// Eq. 18-19, elementwise: P_g at `t_m` with `t_hat`, `t_phi_sum`, `m`, `k`, `o`.
#[pyfunction]
pub fn give_up_probability(
    t_m: Vec<f64>,
    t_hat: Vec<f64>,
    t_phi_sum: Vec<f64>,
    m: Vec<f64>,
    k: Vec<f64>,
    o: Vec<f64>,
) -> Vec<f64> {
    (0..t_m.len())
        .map(|i| {
            let p = give_up_params(k[i], o[i]);
            forage_decision::give_up_probability(t_m[i], t_hat[i], t_phi_sum[i], m[i], &p)
        })
        .collect()
}

/// Eq. 20 as written, elementwise: `M = -2 O t_phi_sum / (t_Phi - 2 t_hat + 1)` (no guard).
#[pyfunction]
pub fn eq20_m(t_phi_sum: Vec<f64>, t_big_phi: Vec<f64>, t_hat: Vec<f64>, o: Vec<f64>) -> Vec<f64> {
    (0..t_phi_sum.len())
        .map(|i| forage_decision::eq20_m(t_phi_sum[i], t_big_phi[i], t_hat[i], o[i]))
        .collect()
}

/// m-agu's closed form of Eq. 18-20, elementwise.
#[pyfunction]
pub fn adaptive_give_up_probability(
    t_m: Vec<f64>,
    t_hat: Vec<f64>,
    t_big_phi: Vec<f64>,
    k: Vec<f64>,
    o: Vec<f64>,
) -> Vec<f64> {
    (0..t_m.len())
        .map(|i| {
            let p = give_up_params(k[i], o[i]);
            forage_decision::give_up_probability_adaptive(t_m[i], t_hat[i], t_big_phi[i], &p)
        })
        .collect()
}

/// The give-up CDF `G = (P_t - P_0) / (1 - P_0)` clamped to [0, 1], elementwise.
#[pyfunction]
pub fn rescale(p_t: Vec<f64>, p_0: Vec<f64>) -> Vec<f64> {
    p_t.iter()
        .zip(&p_0)
        .map(|(a, b)| forage_decision::rescale(*a, *b))
        .collect()
}

fn strategy(py: Python<'_>, name: &str) -> PyResult<StrategyKind> {
    name.parse().map_err(|e: forage_decision::UnknownStrategy| {
        forage_error(
            py,
            &format!("strategy: {e}"),
            "strategy",
            StrategyKind::ALL.map(|k| k.name().to_string()).into(),
        )
    })
}

/// A strategy's give-up at `t_m` for estimates `est` (rows of t_PS, t_DC, t_PC, t_DN, t_S,
/// t_H) on cache side `side` (`DC` or `PC`): under `per-look` the P_g drawn at each look
/// (the strategy's Eq. 18-19 P_g; for a strategy without one, its per-activity G), under
/// `threshold` the rescaled G.
#[pyfunction]
pub fn strategy_give_up(
    py: Python<'_>,
    name: &str,
    reading: &str,
    side: &str,
    t_m: Vec<f64>,
    est: Vec<[f64; 6]>,
    params: &Bound<'_, PyAny>,
) -> PyResult<Vec<f64>> {
    let kind = strategy(py, name)?;
    let draw = match reading {
        "per-look" => GiveUpDraw::PerLook,
        "threshold" => GiveUpDraw::Threshold,
        other => {
            return Err(forage_error(
                py,
                &format!("reading: {other:?} is not one of per-look, threshold"),
                "reading",
                vec!["per-look".into(), "threshold".into()],
            ));
        }
    };
    let side = match side {
        "DC" => CacheSide::Dropping,
        "PC" => CacheSide::Picking,
        other => {
            return Err(forage_error(
                py,
                &format!("side: {other:?} is not one of DC, PC"),
                "side",
                vec!["DC".into(), "PC".into()],
            ));
        }
    };
    let s = build(kind, &decision_params(py, params)?);
    Ok(t_m
        .iter()
        .zip(&est)
        .map(|(t, e)| {
            let est = Estimates { t: *e };
            let ctx = GiveUpCtx {
                est: &est,
                side,
                t_m: *t,
            };
            match draw {
                GiveUpDraw::PerLook => s
                    .give_up_probability(&ctx)
                    .unwrap_or_else(|| s.give_up_cdf(&ctx)),
                GiveUpDraw::Threshold => s.give_up_cdf(&ctx),
            }
        })
        .collect())
}

/// A strategy's P? for estimates `est` (and, for the oracle, the true cache delay).
#[pyfunction]
pub fn strategy_partition_probability(
    py: Python<'_>,
    name: &str,
    est: Vec<[f64; 6]>,
    true_cache_delay: Vec<f64>,
    params: &Bound<'_, PyAny>,
) -> PyResult<Vec<f64>> {
    let s = build(strategy(py, name)?, &decision_params(py, params)?);
    Ok(est
        .iter()
        .zip(&true_cache_delay)
        .map(|(e, d)| {
            let est = Estimates { t: *e };
            s.partition_probability(&PartitionCtx {
                est: &est,
                oracle_cache_delay: *d,
            })
        })
        .collect())
}
