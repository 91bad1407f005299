//! One-dimensional motions under velocity, acceleration and jerk limits, built from phases of
//! constant jerk: the rest-to-rest profile the time law runs along each straight segment, and
//! the quickest stop from a moving state that the robot client brakes with.
//!
//! # Behaviour
//! [`JerkProfile::rest_to_rest`] is the time-optimal seven-phase ("S-curve") profile from
//! rest at 0 to rest at `distance`: jerk up, hold acceleration, jerk down, cruise, and the
//! mirror image. Short distances drop the cruise and then the acceleration holds, lowering the
//! peak velocity until the profile fits. [`JerkProfile::brake`] decelerates from a velocity
//! and acceleration to rest as fast as the limits allow, without reversing.
//!
//! Position, velocity and acceleration are continuous and jerk stays within its limit, so any
//! finite difference of sampled positions (a weighted average of the derivative it estimates)
//! stays within the limits too.

/// Position, velocity, acceleration and jerk of a 1-D motion at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematics1 {
    pub position: f64,
    pub velocity: f64,
    pub acceleration: f64,
    pub jerk: f64,
}

/// Limits of a 1-D motion; all positive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits1 {
    pub velocity: f64,
    pub acceleration: f64,
    pub jerk: f64,
}

/// One phase of constant jerk: how long it lasts (s, > 0) and its jerk. A profile's phases
/// from rest reproduce it exactly ([`JerkProfile::unit_from_phases`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseSpec {
    pub duration: f64,
    pub jerk: f64,
}

/// Phases that do not make a rest-to-rest motion from 0 to 1.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PhaseError {
    #[error(
        "phases[{index}]: duration {duration} and jerk {jerk} must be finite, the duration > 0"
    )]
    Phase {
        index: usize,
        duration: f64,
        jerk: f64,
    },
    #[error(
        "phases: they end at position {position}, velocity {velocity}, acceleration \
         {acceleration}: not at rest at 1"
    )]
    NotAtRest {
        position: f64,
        velocity: f64,
        acceleration: f64,
    },
}

/// How far from rest at 1 the end of a unit profile may be, relative to the profile's peaks:
/// rounding leaves about 1e-15, a wrong phase far more.
const UNIT_END_TOLERANCE: f64 = 1e-9;

/// A phase of constant jerk, with the state it starts from.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Phase {
    start_time: f64,
    duration: f64,
    jerk: f64,
    position: f64,
    velocity: f64,
    acceleration: f64,
}

impl Phase {
    fn at(&self, dt: f64) -> Kinematics1 {
        let j = self.jerk;
        let a = self.acceleration;
        let v = self.velocity;
        Kinematics1 {
            position: self.position + dt * (v + dt * (a / 2.0 + dt * j / 6.0)),
            velocity: v + dt * (a + dt * j / 2.0),
            acceleration: a + dt * j,
            jerk: j,
        }
    }
}

/// A 1-D motion made of constant-jerk phases, at rest at its end.
#[derive(Debug, Clone, PartialEq)]
pub struct JerkProfile {
    phases: Vec<Phase>,
    end_position: f64,
    duration: f64,
}

impl JerkProfile {
    /// Chains phases of `(duration, jerk)` from an initial state; the end state is taken to be
    /// rest at `end_position` (the exact value the phases integrate to up to rounding).
    fn from_phases(initial: Kinematics1, steps: &[(f64, f64)], end_position: Option<f64>) -> Self {
        let mut phases = Vec::with_capacity(steps.len());
        let mut state = initial;
        let mut time = 0.0;
        for &(duration, jerk) in steps.iter().filter(|(duration, _)| *duration > 0.0) {
            let phase = Phase {
                start_time: time,
                duration,
                jerk,
                position: state.position,
                velocity: state.velocity,
                acceleration: state.acceleration,
            };
            state = phase.at(duration);
            time += duration;
            phases.push(phase);
        }
        JerkProfile {
            phases,
            end_position: end_position.unwrap_or(state.position),
            duration: time,
        }
    }

    /// No motion: at rest at 1 from time 0 (the profile of a segment between equal
    /// waypoints).
    pub fn still() -> Self {
        JerkProfile::from_phases(Kinematics1::default(), &[], Some(1.0))
    }

    /// The motion from rest at 0 made of `phases`, which must end at rest at 1 (the path
    /// parameter of a segment); the same phases give the same profile, bit for bit.
    pub fn unit_from_phases(phases: &[PhaseSpec]) -> Result<Self, PhaseError> {
        let mut steps = Vec::with_capacity(phases.len());
        for (index, phase) in phases.iter().enumerate() {
            let PhaseSpec { duration, jerk } = *phase;
            if !(duration.is_finite() && duration > 0.0 && jerk.is_finite()) {
                return Err(PhaseError::Phase {
                    index,
                    duration,
                    jerk,
                });
            }
            steps.push((duration, jerk));
        }
        let profile = JerkProfile::from_phases(Kinematics1::default(), &steps, Some(1.0));
        let end = profile
            .phases
            .last()
            .map_or(Kinematics1::default(), |p| p.at(p.duration));
        let peaks = profile.peaks();
        let near = |value: f64, target: f64, scale: f64| {
            (value - target).abs() <= UNIT_END_TOLERANCE * scale.max(1.0)
        };
        if near(end.position, 1.0, 1.0)
            && near(end.velocity, 0.0, peaks.velocity)
            && near(end.acceleration, 0.0, peaks.acceleration)
        {
            Ok(profile)
        } else {
            Err(PhaseError::NotAtRest {
                position: end.position,
                velocity: end.velocity,
                acceleration: end.acceleration,
            })
        }
    }

    /// The constant-jerk phases of the motion, in order.
    pub fn phases(&self) -> impl ExactSizeIterator<Item = PhaseSpec> + '_ {
        self.phases.iter().map(|p| PhaseSpec {
            duration: p.duration,
            jerk: p.jerk,
        })
    }

    /// The time-optimal motion from rest at 0 to rest at `distance` (> 0) within `limits`.
    pub fn rest_to_rest(distance: f64, limits: Limits1) -> Self {
        let Limits1 {
            velocity: v_max,
            acceleration: a_max,
            jerk: j_max,
        } = limits;
        // The jerk and hold times of a ramp from rest to `v`: the acceleration limit is
        // reached (and held) only when `v` is above the knee A²/J.
        let ramp = |v: f64| -> (f64, f64) {
            if v * j_max >= a_max * a_max {
                (a_max / j_max, v / a_max - a_max / j_max)
            } else {
                ((v / j_max).sqrt(), 0.0)
            }
        };
        // Distance covered ramping up to `v` and back down (each ramp covers v·T/2).
        let ramp_distance = |v: f64| {
            let (jerk_time, hold_time) = ramp(v);
            v * (2.0 * jerk_time + hold_time)
        };
        let peak = if ramp_distance(v_max) <= distance {
            v_max
        } else {
            let knee = a_max * a_max / j_max;
            let with_hold = 0.5 * (-knee + (knee * knee + 4.0 * a_max * distance).sqrt());
            if with_hold >= knee {
                with_hold
            } else {
                (distance * distance * j_max / 4.0).cbrt()
            }
        };
        let (jerk_time, hold_time) = ramp(peak);
        let cruise_time = ((distance - ramp_distance(peak)) / peak).max(0.0);
        let steps = [
            (jerk_time, j_max),
            (hold_time, 0.0),
            (jerk_time, -j_max),
            (cruise_time, 0.0),
            (jerk_time, -j_max),
            (hold_time, 0.0),
            (jerk_time, j_max),
        ];
        JerkProfile::from_phases(Kinematics1::default(), &steps, Some(distance))
    }

    /// The quickest stop, without reversing, from `velocity` (>= 0) and `acceleration`, both
    /// within `limits`, starting at position 0.
    ///
    /// Jerk −J takes the acceleration down to a braking level (−A at most), holds it, and +J
    /// brings it back to zero exactly as the velocity reaches zero.
    pub fn brake(velocity: f64, acceleration: f64, limits: Limits1) -> Self {
        let Limits1 {
            acceleration: a_max,
            jerk: j_max,
            ..
        } = limits;
        let initial = Kinematics1 {
            position: 0.0,
            velocity,
            acceleration,
            jerk: 0.0,
        };
        if velocity <= 0.0 && acceleration == 0.0 {
            return JerkProfile::from_phases(initial, &[], None);
        }
        // Deepest deceleration `d` (> 0) of a down-up ramp that ends at rest without a hold:
        // v0 + (a0² − 2d²)/(2J) = 0. A state already ramping out of a stop (v0 < a0²/2J with
        // a0 < 0) starts the final ramp at once.
        let depth = (acceleration * acceleration / 2.0 + j_max * velocity)
            .sqrt()
            .max(-acceleration);
        let (depth, hold_time) = if depth <= a_max {
            (depth, 0.0)
        } else {
            (
                a_max,
                (velocity + acceleration * acceleration / (2.0 * j_max) - a_max * a_max / j_max)
                    / a_max,
            )
        };
        let steps = [
            ((acceleration + depth) / j_max, -j_max),
            (hold_time.max(0.0), 0.0),
            (depth / j_max, j_max),
        ];
        JerkProfile::from_phases(initial, &steps, None)
    }

    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Where the motion comes to rest.
    pub fn end_position(&self) -> f64 {
        self.end_position
    }

    /// The state at time `t`; before 0 the start state, after the end rest at the end.
    pub fn at(&self, t: f64) -> Kinematics1 {
        self.at_by(t, || {
            self.phases
                .partition_point(|p| p.start_time <= t)
                .saturating_sub(1)
        })
    }

    /// The state at time `t`, to the bit [`JerkProfile::at`]'s, for times asked in order:
    /// `phase` is the phase of the last time asked (0 before the first), from which the phase
    /// of `t`, no earlier, is found by walking forward instead of by a binary search. The
    /// phases start in order, so the walk stops at the phase the search finds.
    pub fn at_onward(&self, t: f64, phase: &mut usize) -> Kinematics1 {
        self.at_by(t, || {
            while self
                .phases
                .get(*phase + 1)
                .is_some_and(|next| next.start_time <= t)
            {
                *phase += 1;
            }
            *phase
        })
    }

    /// The state at time `t`, in the phase `phase` finds where `t` falls inside the motion.
    fn at_by(&self, t: f64, phase: impl FnOnce() -> usize) -> Kinematics1 {
        if t >= self.duration {
            return Kinematics1 {
                position: self.end_position,
                ..Kinematics1::default()
            };
        }
        let phase = &self.phases[phase()];
        phase.at((t - phase.start_time).max(0.0))
    }

    /// The largest |velocity|, |acceleration| and |jerk| the motion reaches.
    pub fn peaks(&self) -> Kinematics1 {
        let mut peak = Kinematics1::default();
        for phase in &self.phases {
            let end = phase.at(phase.duration);
            peak.velocity = peak
                .velocity
                .max(phase.velocity.abs())
                .max(end.velocity.abs());
            peak.acceleration = peak
                .acceleration
                .max(phase.acceleration.abs())
                .max(end.acceleration.abs());
            peak.jerk = peak.jerk.max(phase.jerk.abs());
            // Velocity peaks inside a phase where the acceleration crosses zero.
            if phase.jerk != 0.0 {
                let crossing = -phase.acceleration / phase.jerk;
                if crossing > 0.0 && crossing < phase.duration {
                    peak.velocity = peak.velocity.max(phase.at(crossing).velocity.abs());
                }
            }
        }
        peak
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PANDA_JOINT2: Limits1 = Limits1 {
        velocity: 2.1515,
        acceleration: 7.499,
        jerk: 3749.999,
    };

    /// Central differences of the profile's own position and velocity agree with the velocity
    /// and acceleration it reports, and nothing exceeds the limits.
    fn assert_consistent(profile: &JerkProfile, limits: Limits1) {
        let h = 1e-6;
        let steps = 2000;
        for k in 0..=steps {
            let t = profile.duration() * k as f64 / steps as f64;
            let s = profile.at(t);
            assert!(
                s.velocity.abs() <= limits.velocity * (1.0 + 1e-9),
                "velocity {} at {t}",
                s.velocity
            );
            assert!(
                s.acceleration.abs() <= limits.acceleration * (1.0 + 1e-9),
                "acceleration {} at {t}",
                s.acceleration
            );
            assert!(s.jerk.abs() <= limits.jerk, "jerk {} at {t}", s.jerk);
            if t > h && t < profile.duration() - h {
                let (before, after) = (profile.at(t - h), profile.at(t + h));
                let velocity = (after.position - before.position) / (2.0 * h);
                let acceleration = (after.velocity - before.velocity) / (2.0 * h);
                assert!(
                    (velocity - s.velocity).abs() < 1e-6 * limits.velocity,
                    "velocity at {t}"
                );
                assert!(
                    (acceleration - s.acceleration).abs() < 1e-3 * limits.acceleration,
                    "acceleration at {t}"
                );
            }
        }
    }

    #[test]
    fn rest_to_rest_ends_exactly_at_rest_at_the_distance() {
        for distance in [1e-6, 1e-3, 0.01, 0.1, 0.5, 1.0, 3.0, 10.0] {
            let profile = JerkProfile::rest_to_rest(distance, PANDA_JOINT2);
            let end = profile.at(profile.duration());
            assert_eq!(
                (end.position, end.velocity, end.acceleration),
                (distance, 0.0, 0.0)
            );
            let just_before = profile.at(profile.duration() * (1.0 - 1e-12));
            assert!(
                (just_before.position - distance).abs() < 1e-9 * distance.max(1.0),
                "{distance}"
            );
            assert_eq!(
                profile.at(0.0),
                Kinematics1 {
                    jerk: PANDA_JOINT2.jerk,
                    ..Kinematics1::default()
                }
            );
            assert_consistent(&profile, PANDA_JOINT2);
        }
    }

    #[test]
    fn a_long_move_cruises_at_the_velocity_limit_for_the_optimal_time() {
        let Limits1 {
            velocity: v,
            acceleration: a,
            jerk: j,
        } = PANDA_JOINT2;
        let distance = 4.0;
        let profile = JerkProfile::rest_to_rest(distance, PANDA_JOINT2);
        // Ramping to v takes v/a + a/j and covers half of v times that, twice.
        assert!((profile.duration() - (distance / v + v / a + a / j)).abs() < 1e-12);
        let peaks = profile.peaks();
        assert!((peaks.velocity - v).abs() < 1e-12 && (peaks.acceleration - a).abs() < 1e-12);
    }

    /// Walking the phases onward answers what the binary search answers, to the bit, at
    /// every time of a sweep in order: before the start, on every phase boundary, repeated
    /// times, inside phases and after the end.
    #[test]
    fn walking_the_phases_onward_answers_as_the_search_does() {
        for distance in [1e-6, 0.1, 1.0, 10.0] {
            let profile = JerkProfile::rest_to_rest(distance, PANDA_JOINT2);
            let mut times: Vec<f64> = profile.phases.iter().map(|p| p.start_time).collect();
            let duration = profile.duration();
            times.extend((0..=1000).map(|k| k as f64 * duration / 997.0));
            times.extend([-1.0, 0.0, duration, duration * 1.5]);
            times.sort_by(f64::total_cmp);
            let repeated: Vec<f64> = times.iter().flat_map(|&t| [t, t]).collect();
            let mut phase = 0;
            for t in repeated {
                assert_eq!(profile.at_onward(t, &mut phase), profile.at(t), "t = {t}");
            }
            assert_eq!(phase, profile.phases.len() - 1);
        }
    }

    #[test]
    fn a_short_move_never_reaches_the_limits_it_does_not_need() {
        // 1 µrad: neither the velocity nor the acceleration limit is reached.
        let profile = JerkProfile::rest_to_rest(1e-6, PANDA_JOINT2);
        let peaks = profile.peaks();
        assert!(
            peaks.velocity < PANDA_JOINT2.velocity
                && peaks.acceleration < PANDA_JOINT2.acceleration
        );
        assert_eq!(peaks.jerk, PANDA_JOINT2.jerk);
        // Four jerk phases of (d/2j)^(1/3) each.
        let phase = (1e-6 / (2.0 * PANDA_JOINT2.jerk)).cbrt();
        assert!((profile.duration() - 4.0 * phase).abs() < 1e-12);
    }

    #[test]
    fn brake_stops_from_any_reachable_state_without_reversing() {
        let limits = PANDA_JOINT2;
        for velocity in [0.0, 1e-4, 0.01, 0.3, 1.0, 2.1515] {
            for fraction in [-1.0, -0.5, 0.0, 0.5, 1.0] {
                let acceleration = fraction * limits.acceleration;
                // States a motion within the limits can be in: slowing down no faster than
                // the jerk limit can bring to rest.
                if acceleration < 0.0
                    && velocity < acceleration * acceleration / (2.0 * limits.jerk)
                {
                    continue;
                }
                let brake = JerkProfile::brake(velocity, acceleration, limits);
                let end = brake.at(brake.duration());
                assert_eq!((end.velocity, end.acceleration), (0.0, 0.0));
                let last = brake.phases.last().map(|p| p.at(p.duration));
                if let Some(last) = last {
                    assert!(
                        last.velocity.abs() < 1e-9 && last.acceleration.abs() < 1e-9,
                        "{velocity} {acceleration}: {last:?}"
                    );
                    assert!((last.position - brake.end_position()).abs() < 1e-12);
                }
                let steps = 1000;
                for k in 0..=steps {
                    let s = brake.at(brake.duration() * k as f64 / steps as f64);
                    assert!(
                        s.velocity >= -1e-9,
                        "reversed from {velocity}, {acceleration}"
                    );
                    assert!(s.acceleration.abs() <= limits.acceleration * (1.0 + 1e-9));
                }
            }
        }
    }

    #[test]
    fn a_unit_profile_is_rebuilt_bit_for_bit_from_its_phases() {
        for (velocity, acceleration, jerk) in
            [(2.1, 7.5, 3750.0), (1e3, 4e5, 7e8), (0.3, 40.0, 1e3)]
        {
            let limits = Limits1 {
                velocity,
                acceleration,
                jerk,
            };
            let profile = JerkProfile::rest_to_rest(1.0, limits);
            let phases: Vec<PhaseSpec> = profile.phases().collect();
            assert_eq!(JerkProfile::unit_from_phases(&phases).unwrap(), profile);
        }
        assert_eq!(
            JerkProfile::unit_from_phases(&[]).unwrap_err(),
            PhaseError::NotAtRest {
                position: 0.0,
                velocity: 0.0,
                acceleration: 0.0
            }
        );
    }

    #[test]
    fn phases_that_do_not_end_at_rest_at_one_are_refused() {
        let mut phases: Vec<PhaseSpec> = JerkProfile::rest_to_rest(1.0, PANDA_JOINT2)
            .phases()
            .collect();
        phases[3].duration *= 1.01;
        let error = JerkProfile::unit_from_phases(&phases).unwrap_err();
        assert!(error.to_string().ends_with("not at rest at 1"), "{error}");
        phases[3].duration = f64::NAN;
        assert_eq!(
            JerkProfile::unit_from_phases(&phases)
                .unwrap_err()
                .to_string(),
            format!(
                "phases[3]: duration NaN and jerk {} must be finite, the duration > 0",
                phases[3].jerk
            )
        );
        phases[3].duration = -1.0;
        assert!(matches!(
            JerkProfile::unit_from_phases(&phases),
            Err(PhaseError::Phase { index: 3, .. })
        ));
    }

    #[test]
    fn brake_from_full_speed_is_the_mirror_of_a_ramp_up() {
        let Limits1 {
            velocity: v,
            acceleration: a,
            jerk: j,
        } = PANDA_JOINT2;
        let brake = JerkProfile::brake(v, 0.0, PANDA_JOINT2);
        assert!((brake.duration() - (v / a + a / j)).abs() < 1e-12);
        assert!((brake.end_position() - v * (v / a + a / j) / 2.0).abs() < 1e-12);
    }
}
