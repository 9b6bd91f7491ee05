//! The drive torque the model ran on over the order-tracking window, so that a
//! harmonic report can give the window's mean torque (HarmonicSpl.msg).

use std::collections::VecDeque;

/// One piece of a block: the torque goes linearly from `from_nm` at `start`
/// to `to_nm` at `end` (model times, s; N·m).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    start: f64,
    end: f64,
    from_nm: f64,
    to_nm: f64,
}

impl Piece {
    fn at(&self, t: f64) -> f64 {
        if self.end > self.start {
            self.from_nm + (self.to_nm - self.from_nm) * (t - self.start) / (self.end - self.start)
        } else {
            self.from_nm
        }
    }
}

/// The pieces of constant course the model ran, oldest first.
#[derive(Debug, Clone, Default)]
pub struct TorqueHistory {
    pieces: VecDeque<Piece>,
}

impl TorqueHistory {
    /// Add the piece from `start` to `end` (s), its torque linear from
    /// `from_nm` to `to_nm` (N·m).
    pub fn push(&mut self, start: f64, end: f64, from_nm: f64, to_nm: f64) {
        self.pieces.push_back(Piece {
            start,
            end,
            from_nm,
            to_nm,
        });
    }

    /// Forget the pieces that end before model time `t`, s.
    pub fn forget_before(&mut self, t: f64) {
        while self.pieces.front().is_some_and(|p| p.end < t) {
            self.pieces.pop_front();
        }
    }

    /// Forget every piece (after an input gap).
    pub fn clear(&mut self) {
        self.pieces.clear();
    }

    /// Time average of the torque over [start, end] (s), N·m: the exact
    /// integral of the linear pieces (the torque of the piece at `start`
    /// when the span is empty; None without any piece).
    pub fn mean(&self, start: f64, end: f64) -> Option<f64> {
        let first = self.pieces.front()?;
        if end <= start {
            let p = self
                .pieces
                .iter()
                .rev()
                .find(|p| p.start <= start)
                .unwrap_or(first);
            return Some(p.at(start));
        }
        let mut integral = 0.0;
        for p in &self.pieces {
            let (a, b) = (p.start.max(start), p.end.min(end));
            if b > a {
                integral += (b - a) * p.at(0.5 * (a + b));
            }
        }
        Some(integral / (end - start))
    }
}
