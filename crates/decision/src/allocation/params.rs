//! The task-allocation decision parameters (MODEL.md §3.3-3.4), their defaults and their
//! validation. Meant for the config section `allocation.decision`, the name its errors use.

#[cfg(test)]
mod tests;

use crate::ParamError;
use crate::params::check;

/// D's rule, config key `allocation.decision.d.rule` (MODEL.md §3.4's `d.rule`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DRule {
    /// `thesis` (default): the thesis's D-R1/D-R2,
    /// [`d_thesis_order`](super::d_thesis_order).
    #[default]
    Thesis,
    /// `gain`: loss against the best neighbour's gain, with a dead band,
    /// [`d_gain_order`](super::d_gain_order).
    Gain,
}

impl DRule {
    /// The config name (`thesis`, `gain`).
    pub fn name(self) -> &'static str {
        match self {
            DRule::Thesis => "thesis",
            DRule::Gain => "gain",
        }
    }
}

/// Where the rooms' marginal utilities come from, config key `allocation.decision.estimator`
/// (MODEL.md §3.3's `estimator`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Estimator {
    /// `learned` (default): the TAMs' learned f_i(r), [`TamCurve`](super::TamCurve).
    #[default]
    Learned,
    /// `curve`: the measured curves of §3.5 (perfect knowledge),
    /// [`ReferenceCurve`](super::ReferenceCurve).
    Curve,
}

impl Estimator {
    /// The config name (`learned`, `curve`).
    pub fn name(self) -> &'static str {
        match self {
            Estimator::Learned => "learned",
            Estimator::Curve => "curve",
        }
    }
}

/// How `estimator = "curve"` reads the measured curves, config key
/// `allocation.decision.curve_shape` (a Choice: docs/notes/allocation-measurements.md, "The
/// gain rule at rest").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CurveShape {
    /// `envelope` (default): the measured curve's least concave majorant,
    /// [`concave_envelope`](super::concave_envelope): diminishing returns as MODEL.md §3.5
    /// assumes them, every measured vertex kept.
    #[default]
    Envelope,
    /// `measured`: the measured means as they are.
    Measured,
}

impl CurveShape {
    /// The config name (`envelope`, `measured`).
    pub fn name(self) -> &'static str {
        match self {
            CurveShape::Envelope => "envelope",
            CurveShape::Measured => "measured",
        }
    }
}

/// What D's TAMs count of their own earlier orders, config key `allocation.decision.d.pending`
/// (a Choice: docs/guide/allocation.md, "Learning and strategies on the engine").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DPending {
    /// `counted` (default): a robot that accepted an order and has not arrived (nor answered
    /// "Negative" since) counts as gone from its room and as arrived in the one it was sent
    /// to, and is not ordered again: the rule decides on the distribution its orders make.
    #[default]
    Counted,
    /// `ignored`: the rule reads the counts of Hi and Bye only, so an order whose robot has not
    /// left by the next period end is given again.
    Ignored,
}

impl DPending {
    /// The config name (`counted`, `ignored`).
    pub fn name(self) -> &'static str {
        match self {
            DPending::Counted => "counted",
            DPending::Ignored => "ignored",
        }
    }
}

/// phi or phi_l, config keys `allocation.decision.phi` and `allocation.decision.phi_l`
/// (MODEL.md §3.4): the level of cooperation between regions, in (0, 1/a] by the thesis.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Cooperation {
    /// `"range-max"` (default, a Choice): 1/a, the top of the range, with a the fastest
    /// decrease of the marginal utility on the scenario's reference curves
    /// ([`fastest_decrease`](super::fastest_decrease)); the engine resolves it from the
    /// curves before a strategy is built.
    #[default]
    RangeMax,
    /// A number: that value.
    Value(f64),
}

impl Cooperation {
    /// The config name of `RangeMax`.
    pub const RANGE_MAX: &'static str = "range-max";

    /// The value: the number, or `range_max` (1/a from the curves) for `RangeMax`; `None` when
    /// `RangeMax` has no curves to read.
    pub fn resolve(self, range_max: Option<f64>) -> Option<f64> {
        match self {
            Cooperation::Value(x) => Some(x),
            Cooperation::RangeMax => range_max,
        }
    }
}

impl std::fmt::Display for Cooperation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Cooperation::RangeMax => f.write_str(Self::RANGE_MAX),
            Cooperation::Value(x) => write!(f, "{x}"),
        }
    }
}

impl serde::Serialize for Cooperation {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Cooperation::RangeMax => s.serialize_str(Self::RANGE_MAX),
            Cooperation::Value(x) => s.serialize_f64(*x),
        }
    }
}

impl<'de> serde::Deserialize<'de> for Cooperation {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Cooperation;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a finite number > 0 or \"range-max\"")
            }
            fn visit_f64<E: serde::de::Error>(self, x: f64) -> Result<Cooperation, E> {
                Ok(Cooperation::Value(x))
            }
            fn visit_i64<E: serde::de::Error>(self, x: i64) -> Result<Cooperation, E> {
                Ok(Cooperation::Value(x as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, x: u64) -> Result<Cooperation, E> {
                Ok(Cooperation::Value(x as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Cooperation, E> {
                if v == Cooperation::RANGE_MAX {
                    Ok(Cooperation::RangeMax)
                } else {
                    Err(E::invalid_value(serde::de::Unexpected::Str(v), &self))
                }
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// D's parameters, config section `allocation.decision.d`.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct DParams {
    /// Which rule (default `thesis`).
    pub rule: DRule,
    /// The gain rule's dead band under `estimator = "curve"` (default 0), finite >= 0.
    pub dead_band_curve: f64,
    /// The gain rule's dead band under `estimator = "learned"` (default 0.5), finite >= 0.
    pub dead_band_learned: f64,
    /// What the rules count of the room's orders in flight (default `counted`).
    pub pending: DPending,
    /// The thesis rule: whether a gap too small for a whole robot still orders one (`true`,
    /// the earlier reading) or nobody (`false`, the default: Eq. 9's 0 < u_i).
    pub min_one: bool,
    /// The gain rule's phi (default 1), finite > 0: the gain rule is forage's, so it keeps the
    /// earlier reading rather than Eq. 9's range.
    pub gain_phi: f64,
}

impl Default for DParams {
    fn default() -> Self {
        DParams {
            rule: DRule::Thesis,
            dead_band_curve: 0.0,
            dead_band_learned: 0.5,
            pending: DPending::Counted,
            min_one: false,
            gain_phi: 1.0,
        }
    }
}

/// Eq. 13's constants, config section `allocation.decision.give_up`:
/// `P_g = 1/(1+exp(K (M (t_i - t_hat)/t_hat + O)))`.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct DoorGiveUpParams {
    /// K, the steepness (default -0.6), finite < 0 so that P_g grows with the search time.
    pub k: f64,
    /// M, the scale of the relative excess time (default 5), finite >= 0.
    pub m: f64,
    /// O, the offset (default -5), finite.
    pub o: f64,
    /// How the give-up is drawn (default `per-look`).
    pub draw: GiveUpDraw,
}

/// How Eq. 13's P_g is compared with chance, config key `allocation.decision.give_up.draw`
/// (MODEL.md §3.4; both are Choices: the thesis gives the probability, not the draw).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum GiveUpDraw {
    /// `per-look` (default): a fresh uniform draw below P_g(t_i) at every look of the door
    /// search gives it up.
    #[default]
    PerLook,
    /// `once`: one uniform draw u per search; the search is given up when P_g(t_i) >= u (P_g
    /// read as the probability of having given up by t_i).
    Once,
}

/// P's thresholds, config key `allocation.decision.p.thresholds` (MODEL.md §3.4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PThresholds {
    /// `properties` (default, a Choice): theta_1 and theta_2 built to keep the thresholds'
    /// stated properties (equal utilities give 1/3 each).
    #[default]
    Properties,
    /// `printed`: Eq. 11-12 exactly as printed (every robot leaves every period).
    Printed,
}

/// P's constants beside rho.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct PParams {
    /// Which thresholds (default `properties`).
    pub thresholds: PThresholds,
}

impl Default for DoorGiveUpParams {
    fn default() -> Self {
        DoorGiveUpParams {
            k: -0.6,
            m: 5.0,
            o: -5.0,
            draw: GiveUpDraw::PerLook,
        }
    }
}

/// All constants of the task-allocation decision mathematics. Every field has a default (the
/// spec's value). Named apart from `forage_core`'s scenario `AllocationParams` (the world).
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct AllocationDecisionParams {
    /// Lambda, the TAMs' learning rate of Eq. 8 (default 0.6), in (0, 1].
    pub lambda: f64,
    /// alpha, the robots' learning rate of Eq. 7 and of Eq. 13's t_hat (default 0.6), in (0, 1].
    pub alpha: f64,
    /// phi, D's robots per object per period under the thesis rule (default `range-max`).
    pub phi: Cooperation,
    /// phi_l, SS / SS-TAM's scale of the leaving probability (default `range-max`).
    pub phi_l: Cooperation,
    /// rho, the steepness of P's thresholds (default 4/3), finite > 0.
    pub rho: f64,
    /// P's thresholds.
    pub p: PParams,
    /// How many hops a "Robot-Robot updating" report is relayed at most (default 3), in
    /// [0, 64] (0: only the origin's own neighbours hear it).
    pub relay_hops: u32,
    /// D's rule and dead bands.
    pub d: DParams,
    /// Where s_i comes from (default `learned`).
    pub estimator: Estimator,
    /// How `estimator = "curve"` reads the curves (default `envelope`).
    pub curve_shape: CurveShape,
    /// Eq. 13's K, M and O.
    pub give_up: DoorGiveUpParams,
}

impl Default for AllocationDecisionParams {
    fn default() -> Self {
        AllocationDecisionParams {
            lambda: 0.6,
            alpha: 0.6,
            phi: Cooperation::RangeMax,
            phi_l: Cooperation::RangeMax,
            rho: 4.0 / 3.0,
            p: PParams::default(),
            relay_hops: 3,
            d: DParams::default(),
            estimator: Estimator::Learned,
            curve_shape: CurveShape::Envelope,
            give_up: DoorGiveUpParams::default(),
        }
    }
}

/// The largest `relay_hops` accepted: far above the diameter of any structure over the teams
/// of MODEL.md (a ring of 32 has diameter 16).
const MAX_RELAY_HOPS: u32 = 64;

fn check_rate(x: f64, key: &'static str) -> Result<(), ParamError> {
    check(x > 0.0 && x <= 1.0, key, x, "a number in (0, 1]")
}

fn check_positive(x: f64, key: &'static str) -> Result<(), ParamError> {
    check(x.is_finite() && x > 0.0, key, x, "a finite number > 0")
}

fn check_cooperation(c: Cooperation, key: &'static str) -> Result<(), ParamError> {
    match c {
        Cooperation::RangeMax => Ok(()),
        Cooperation::Value(x) => check(
            x.is_finite() && x > 0.0,
            key,
            x,
            "a finite number > 0 or \"range-max\"",
        ),
    }
}

fn check_non_negative(x: f64, key: &'static str) -> Result<(), ParamError> {
    check(x.is_finite() && x >= 0.0, key, x, "a finite number >= 0")
}

impl AllocationDecisionParams {
    /// The gain rule's dead band for the configured estimator (`d.dead_band_curve` or
    /// `d.dead_band_learned`).
    pub fn dead_band(&self) -> f64 {
        match self.estimator {
            Estimator::Curve => self.d.dead_band_curve,
            Estimator::Learned => self.d.dead_band_learned,
        }
    }

    /// Checks every field; the first violation is returned, naming its key and what is allowed.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_rate(self.lambda, "allocation.decision.lambda")?;
        check_rate(self.alpha, "allocation.decision.alpha")?;
        check_cooperation(self.phi, "allocation.decision.phi")?;
        check_cooperation(self.phi_l, "allocation.decision.phi_l")?;
        check_positive(self.d.gain_phi, "allocation.decision.d.gain_phi")?;
        check_positive(self.rho, "allocation.decision.rho")?;
        check(
            self.relay_hops <= MAX_RELAY_HOPS,
            "allocation.decision.relay_hops",
            self.relay_hops,
            "an integer in [0, 64]",
        )?;
        check_non_negative(
            self.d.dead_band_curve,
            "allocation.decision.d.dead_band_curve",
        )?;
        check_non_negative(
            self.d.dead_band_learned,
            "allocation.decision.d.dead_band_learned",
        )?;
        let k = self.give_up.k;
        check(
            k.is_finite() && k < 0.0,
            "allocation.decision.give_up.k",
            k,
            "a finite number < 0",
        )?;
        check_non_negative(self.give_up.m, "allocation.decision.give_up.m")?;
        let o = self.give_up.o;
        check(
            o.is_finite(),
            "allocation.decision.give_up.o",
            o,
            "a finite number",
        )
    }
}
