//! Loops that would run past the scene's limit, refused when that becomes
//! clear rather than when the limit is reached. A loop body that builds
//! objects costs microseconds a pass, so a million passes take seconds;
//! but how many passes a counting loop makes is known long before:
//!
//! - a `#for` knows its count before its first pass: (end − start) / step;
//! - a `#while` whose condition is one comparison that closes by the same
//!   step on every pass (`I < N` with `I = I + S`) will make gap / step
//!   more passes. Three passes with the same step are the evidence; a loop
//!   whose step changes (`I = I * 2`) is left to the plain limit.
//!
//! Either is refused at once when its passes would take the scene past
//! [`MAX_ITERATIONS`]: the plain count would refuse it anyway, later.

use super::cursor::{Cursor, Result, MAX_ITERATIONS};
use super::lexer::Pos;

/// How a `#while` condition's one comparison moved over the last passes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Trend {
    /// The comparison on the last pass.
    last: Option<Comparison>,
    /// How much the gap shrank in the last pass.
    step: Option<f64>,
    /// Passes in a row with the same step.
    steady: u32,
}

/// Passes with the same step before a loop's count is projected.
const STEADY_PASSES: u32 = 2;

/// The comparison of a loop condition, as read: `x op y`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Comparison {
    pub op: char,
    pub x: f64,
    pub y: f64,
}

impl Comparison {
    /// The direction in which `x - y` closes the comparison: +1 for `<`
    /// (it ends once x reaches y), -1 for `>`, none for `=` and `!=`.
    fn sense(&self) -> Option<f64> {
        match self.op {
            '<' | '≤' => Some(1.0),
            '>' | '≥' => Some(-1.0),
            _ => None,
        }
    }
}

impl Trend {
    /// Takes the comparisons of this pass's condition (true, so the loop
    /// runs again) and returns the passes still to come when the step is
    /// steady, else `None`.
    pub fn pass(&mut self, comparisons: &[Comparison]) -> Option<(f64, f64)> {
        let [c] = comparisons else {
            *self = Trend::default();
            return None;
        };
        let Some(sense) = c.sense() else {
            *self = Trend::default();
            return None;
        };
        let gap = sense * (c.y - c.x);
        // The step from each side's own change: `8 - 1e-320` is 8, but
        // `1e-320 - 0` is not 0.
        let step = self
            .last
            .filter(|l| l.op == c.op)
            .map(|l| sense * ((c.x - l.x) - (c.y - l.y)));
        let same = match (step, self.step) {
            (Some(s), Some(p)) => s > 0.0 && (s - p).abs() <= 1e-9 * s.abs().max(p.abs()),
            _ => false,
        };
        self.steady = if same { self.steady + 1 } else { 0 };
        self.last = Some(*c);
        self.step = step;
        match step {
            Some(s) if self.steady >= STEADY_PASSES => Some((gap / s, s)),
            _ => None,
        }
    }
}

impl Cursor {
    /// Refuses a loop at `pos` that is due to run `passes` more times.
    pub(crate) fn check_projected(
        &self,
        pos: Pos,
        passes: f64,
        step: f64,
        what: &str,
    ) -> Result<()> {
        let left = MAX_ITERATIONS.saturating_sub(self.iterations) as f64;
        // A margin for the rounding of the gap's division.
        if passes > left * (1.0 + 1e-9) + 1.0 {
            let times = if passes.is_finite() {
                format!("about {passes:.3e} more times")
            } else {
                "for ever".into()
            };
            let step = if (1e-4..1e6).contains(&step.abs()) {
                format!("{step}")
            } else {
                format!("{step:e}")
            };
            return self.err(
                pos,
                format!(
                    "this {what} would run {times} at its step of {step} a pass, past the limit of {MAX_ITERATIONS} loop passes in a scene: refused as runaway"
                ),
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lt(x: f64, y: f64) -> [Comparison; 1] {
        [Comparison { op: '<', x, y }]
    }

    #[test]
    fn a_steady_step_is_projected() {
        let mut t = Trend::default();
        assert_eq!(t.pass(&lt(0.0, 8.0)), None);
        assert_eq!(t.pass(&lt(1e-320, 8.0)), None);
        assert_eq!(t.pass(&lt(2e-320, 8.0)), None);
        let (passes, step) = t.pass(&lt(3e-320, 8.0)).expect("steady");
        assert_eq!(step, 1e-320);
        assert!(passes > 1e300, "{passes}");
    }

    #[test]
    fn a_changing_step_is_not() {
        let mut t = Trend::default();
        let mut x = 1e-9;
        for _ in 0..10 {
            assert_eq!(t.pass(&lt(x, 1000.0)), None, "doubling from {x}");
            x *= 2.0;
        }
        // A gap that does not close (a flag set later) is not projected.
        let mut t = Trend::default();
        for _ in 0..10 {
            assert_eq!(t.pass(&lt(0.0, 1.0)), None);
        }
        // Two comparisons: left to the plain limit.
        let mut t = Trend::default();
        let two = |x| {
            [
                Comparison { op: '<', x, y: 9.0 },
                Comparison {
                    op: '>',
                    x,
                    y: -1.0,
                },
            ]
        };
        for i in 0..10 {
            assert_eq!(t.pass(&two(f64::from(i))), None);
        }
    }
}
