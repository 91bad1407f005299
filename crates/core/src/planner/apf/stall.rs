//! The report's local-minimum test (§2.6.2): the configuration three steps back, `q_i`, is
//! within ε of each of the three configurations after it.

use crate::robot::JointVector;

/// Remembers the last four configurations and says when the arm has stalled.
#[derive(Debug, Clone)]
pub struct StallDetector {
    recent: [JointVector; 4],
    len: usize,
    epsilon: f64,
}

impl StallDetector {
    pub fn new(epsilon: f64) -> Self {
        StallDetector {
            recent: [JointVector::zeros(); 4],
            len: 0,
            epsilon,
        }
    }

    /// Forgets the history (after a random walk moved the arm elsewhere).
    pub fn reset(&mut self) {
        self.len = 0;
    }

    /// Records a new configuration; true when `‖q_i − q_{i+k}‖ < ε` for k = 1, 2, 3.
    pub fn push(&mut self, q: &JointVector) -> bool {
        if self.len == 4 {
            self.recent.rotate_left(1);
            self.len = 3;
        }
        self.recent[self.len] = *q;
        self.len += 1;
        self.len == 4
            && self.recent[1..]
                .iter()
                .all(|later| (later - self.recent[0]).norm() < self.epsilon)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(x: f64) -> JointVector {
        JointVector::from_element(0.0) + JointVector::x() * x
    }

    #[test]
    fn steady_progress_is_not_a_stall() {
        let mut d = StallDetector::new(0.015);
        assert!((0..20).all(|i| !d.push(&q(i as f64 * 0.01))));
    }

    #[test]
    fn oscillating_in_place_is_a_stall_after_four_configurations() {
        let mut d = StallDetector::new(0.015);
        assert!(!d.push(&q(0.0)));
        assert!(!d.push(&q(0.01)));
        assert!(!d.push(&q(0.0)));
        assert!(d.push(&q(0.01)));
    }

    #[test]
    fn reset_forgets_the_history() {
        let mut d = StallDetector::new(0.015);
        for _ in 0..3 {
            d.push(&q(0.0));
        }
        d.reset();
        assert!(!d.push(&q(0.0)));
    }
}
