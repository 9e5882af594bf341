//! What a fit may change: the parameters declared with a range (`param w_wall:
//! weight = 10 in 1..1000`), and the moves the search tries from a value.

use crate::generate::rng::Xoshiro256;
use crate::ir::{Program, Ratio, Value};

/// How many times the search halves its steps before it stops (SEMANTICS §5.1).
pub const LEVELS: u32 = 4;

/// One parameter the fit may change, with the values it may take.
#[derive(Clone, Debug, PartialEq)]
pub struct Knob {
    /// The parameter's name.
    pub name: String,
    /// The lowest value it may take.
    pub low: Value,
    /// The highest value it may take.
    pub high: Value,
}

/// The parameters of `program` that have a range, in declaration order; with
/// `only` non-empty, just those named there (each must name a ranged parameter).
///
/// # Errors
/// The first name of `only` that is no parameter, or one declared without a range.
pub fn knobs(program: &Program, only: &[String]) -> Result<Vec<Knob>, KnobError> {
    for name in only {
        match program.params.iter().find(|p| &p.name == name) {
            None => {
                let names: Vec<&str> = program.params.iter().map(|p| p.name.as_str()).collect();
                return Err(KnobError::Unknown { name: name.clone(), known: names.join(", ") });
            }
            Some(p) if p.range.is_none() => return Err(KnobError::NoRange { name: name.clone() }),
            Some(_) => {}
        }
    }
    let knobs: Vec<Knob> = program
        .params
        .iter()
        .filter(|p| only.is_empty() || only.contains(&p.name))
        .filter_map(|p| p.range.map(|(low, high)| Knob { name: p.name.clone(), low, high }))
        .collect();
    if knobs.is_empty() {
        return Err(KnobError::NoneRanged);
    }
    Ok(knobs)
}

/// Why the fit has nothing to change.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum KnobError {
    /// No parameter of the program declares a range.
    #[error("no parameter of the program declares a range, so there is nothing to fit")]
    #[diagnostic(
        code(gridlore::fit::no_ranges),
        help("give the parameters to fit a range, e.g. `param w_wall: weight = 10 in 1..1000`")
    )]
    NoneRanged,
    /// `--only NAME` names no parameter.
    #[error("`--only {name}`: the program has no parameter `{name}`")]
    #[diagnostic(code(gridlore::fit::unknown_parameter), help("the parameters are {known}"))]
    Unknown {
        /// The name given.
        name: String,
        /// The program's parameters, comma-separated.
        known: String,
    },
    /// `--only NAME` names a parameter without a range.
    #[error("`--only {name}`: the parameter `{name}` declares no range")]
    #[diagnostic(
        code(gridlore::fit::no_range),
        help("declare the values a fit may try: `param {name}: TYPE = VALUE in LOW..HIGH`")
    )]
    NoRange {
        /// The parameter.
        name: String,
    },
}

impl Knob {
    /// The values one step from `v` at step level `level` (0 coarsest), inside
    /// the range and different from `v`: down first, then up. Weights move by
    /// a factor (2, √2, 2^¼, 2^⅛: they act through their ratios), integers and
    /// ratios by a quarter of the range halved per level, never less than 1
    /// (a ratio: 1 %).
    pub fn moves(&self, v: Value, level: u32) -> Vec<Value> {
        let candidates = match (v, self.low, self.high) {
            (Value::Weight(w), Value::Weight(lo), Value::Weight(hi)) => {
                let factor = 2f64.powf(0.5f64.powi(level as i32));
                let down = ((w as f64 / factor).round() as u64).min(w.saturating_sub(1));
                let up = ((w as f64 * factor).round() as u64).max(w.saturating_add(1));
                vec![Value::Weight(down.clamp(lo, hi)), Value::Weight(up.clamp(lo, hi))]
            }
            (Value::Int(n), Value::Int(lo), Value::Int(hi)) => {
                let step = quarter_step(hi.saturating_sub(lo).unsigned_abs(), level) as i64;
                vec![Value::Int(n.saturating_sub(step).clamp(lo, hi)), Value::Int(n.saturating_add(step).clamp(lo, hi))]
            }
            (Value::Ratio(r), Value::Ratio(lo), Value::Ratio(hi)) => {
                // The range in whole percent, rounded down; steps are whole percent.
                let span = percent_floor(hi).saturating_sub(percent_ceil(lo));
                let step = quarter_step(span, level);
                [shift(r, -(step as i64)), shift(r, step as i64)]
                    .into_iter()
                    .flatten()
                    .map(|x| Value::Ratio(clamp_ratio(x, lo, hi)))
                    .collect()
            }
            _ => Vec::new(),
        };
        let mut out: Vec<Value> = Vec::with_capacity(2);
        for c in candidates {
            if c != v && !out.contains(&c) {
                out.push(c);
            }
        }
        out
    }

    /// A value drawn from the range: weights log-uniformly, integers
    /// uniformly, ratios uniformly in whole percent.
    pub fn random(&self, rng: &mut Xoshiro256) -> Value {
        match (self.low, self.high) {
            (Value::Weight(lo), Value::Weight(hi)) => {
                let (l, h) = ((lo as f64).ln(), (hi as f64).ln());
                let w = (l + rng.next_f64() * (h - l)).exp().round() as u64;
                Value::Weight(w.clamp(lo, hi))
            }
            (Value::Int(lo), Value::Int(hi)) => Value::Int(lo + rng.below(hi.abs_diff(lo) + 1) as i64),
            (Value::Ratio(lo), Value::Ratio(hi)) => {
                let (l, h) = (percent_ceil(lo), percent_floor(hi));
                if l > h {
                    return Value::Ratio(lo);
                }
                let p = l + rng.below(h - l + 1);
                Value::Ratio(Ratio::new(p, 100).map_or(lo, |r| clamp_ratio(r, lo, hi)))
            }
            (low, _) => low,
        }
    }
}

/// A quarter of `span` (rounded up), halved `level` times, at least 1.
fn quarter_step(span: u64, level: u32) -> u64 {
    (span.div_ceil(4) >> level.min(63)).max(1)
}

/// `r` plus `percent` / 100, or `None` below 0.
fn shift(r: Ratio, percent: i64) -> Option<Ratio> {
    let num = i128::from(r.num) * 100 + i128::from(percent) * i128::from(r.den);
    let num = u64::try_from(num).ok()?;
    Ratio::new(num, r.den.checked_mul(100)?)
}

fn clamp_ratio(r: Ratio, lo: Ratio, hi: Ratio) -> Ratio {
    if Value::Ratio(r).at_most(Value::Ratio(lo)) == Some(true) {
        lo
    } else if Value::Ratio(hi).at_most(Value::Ratio(r)) == Some(true) {
        hi
    } else {
        r
    }
}

fn percent_floor(r: Ratio) -> u64 {
    r.floor_of(100)
}

fn percent_ceil(r: Ratio) -> u64 {
    r.ceil_of(100)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn knob(low: Value, high: Value) -> Knob {
        Knob { name: "k".into(), low, high }
    }

    fn pct(p: u64) -> Value {
        Value::Ratio(Ratio::new(p, 100).unwrap_or(Ratio { num: 0, den: 1 }))
    }

    #[test]
    fn weights_move_by_halving_factors_within_the_range() {
        let k = knob(Value::Weight(1), Value::Weight(1000));
        assert_eq!(k.moves(Value::Weight(10), 0), vec![Value::Weight(5), Value::Weight(20)]);
        assert_eq!(k.moves(Value::Weight(10), 1), vec![Value::Weight(7), Value::Weight(14)]);
        // A factor that rounds back to the value still moves by one.
        assert_eq!(k.moves(Value::Weight(2), 3), vec![Value::Weight(1), Value::Weight(3)]);
        // At the ends of the range only the inward move is left.
        assert_eq!(k.moves(Value::Weight(1), 0), vec![Value::Weight(2)]);
        assert_eq!(k.moves(Value::Weight(1000), 0), vec![Value::Weight(500)]);
    }

    #[test]
    fn integers_and_ratios_move_by_a_quarter_of_the_range_halved() {
        let k = knob(Value::Int(3), Value::Int(40));
        assert_eq!(k.moves(Value::Int(5), 0), vec![Value::Int(3), Value::Int(15)]);
        assert_eq!(k.moves(Value::Int(5), 2), vec![Value::Int(3), Value::Int(7)]);
        assert_eq!(k.moves(Value::Int(5), 9), vec![Value::Int(4), Value::Int(6)]);
        let r = knob(pct(50), pct(95));
        assert_eq!(r.moves(pct(70), 0), vec![pct(58), pct(82)]);
        assert_eq!(r.moves(pct(70), 3), vec![pct(69), pct(71)]);
        assert_eq!(r.moves(pct(95), 1), vec![pct(89)]);
    }

    #[test]
    fn random_values_lie_in_the_range() {
        let mut rng = Xoshiro256::seed_from_u64(7);
        for k in [knob(Value::Weight(2), Value::Weight(50)), knob(Value::Int(3), Value::Int(9)), knob(pct(50), pct(95))]
        {
            let mut seen = Vec::new();
            for _ in 0..200 {
                let v = k.random(&mut rng);
                assert_eq!(k.low.at_most(v), Some(true), "{v} below {}", k.low);
                assert_eq!(v.at_most(k.high), Some(true), "{v} above {}", k.high);
                if !seen.contains(&v) {
                    seen.push(v);
                }
            }
            assert!(seen.len() > 5, "{} distinct values only", seen.len());
        }
    }
}
