//! How far each link can move along part of a straight joint-space motion: what a motion
//! check divides each link's clearance by, to know how far it may step without looking.
//!
//! # Behaviour
//! Along the motion `q(t) = q₀ + t·Δq`, a control point `p` moves at a speed of at most
//! `Σ_j |Δq_j| · D_j`, where `D_j` is its distance from joint `j`'s axis
//! ([`ArmState::axis_speeds`]). Two bounds on `D_j` give two bounds on how far it moves
//! over a fraction `h` of the motion:
//! - anywhere, `D_j ≤ R_j` ([`point_sweep_radii`], along the chain of DH origins), so `p`
//!   moves at most `h · S` with `S = Σ_j |Δq_j| R_j`;
//! - from where the step starts, `D_j` as measured there grows only by what the joints after
//!   `j` move `p` relative to that axis (the joints up to `j` turn `p` and the axis together,
//!   or `p` about the axis, and keep `D_j`): at most `h · G_j`, `G_j = Σ_{k>j} |Δq_k| R_k`.
//!   So `p` moves at most `h · A + h² · B` with `A = Σ_j |Δq_j| D_j` and
//!   `B = Σ_j |Δq_j| G_j`.
//!
//! A point cannot have moved `d` before `h = max(d / S, 2d / (A + √(A² + 4Bd)))`, and no
//! point of a link's segment moves farther than the farther of its two ends, so a link with
//! clearance `d` cannot touch anything within the lesser `h` of its two ends. The second
//! bound is the tighter one near obstacles, where `d` is small: the shoulder joints' `R_j`
//! is the arm's whole reach, while the hand is usually half as far from their axes.
//!
//! The meshes' parts reach beyond the links' segments, so with them
//! ([`LinkSweeps::uniform`]) every link takes the whole arm's static radii and the first
//! bound alone.
//!
//! # Cost
//! Per motion, a few dozen multiply-adds; per step, the static bound (eight divisions) and,
//! unless that already reaches the motion's end, one distance from each joint axis for
//! every control point (about 45 cross products) and a square root per control point. A
//! potential-field step is one short motion, which the static bound usually clears whole:
//! taking the axis distances at every step made `apf` on the map3 pair 31 % dearer in
//! instructions (callgrind).

use super::kinematics::{ArmState, point_sweep_radii};
use super::panda::{CONTROL_POINT_COUNT, DOF, JointVector, LINKS};

/// The static sweep radii of every control point and link, and whether the bound from the
/// configuration applies (it does for the links' segments, not for the meshes).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSweeps {
    /// Per control point, per joint, `R_j`.
    points: [[f64; DOF]; CONTROL_POINT_COUNT],
    /// Per link, per joint, the larger of its ends' `R_j`.
    links: [[f64; DOF]; LINKS.len()],
    from_configuration: bool,
}

impl LinkSweeps {
    /// The links' segments between their control points.
    pub fn segments() -> Self {
        let points: [[f64; DOF]; CONTROL_POINT_COUNT] = std::array::from_fn(point_sweep_radii);
        LinkSweeps {
            links: std::array::from_fn(|link| {
                let (a, b) = (LINKS[link].from, LINKS[link].to);
                std::array::from_fn(|j| points[a][j].max(points[b][j]))
            }),
            points,
            from_configuration: true,
        }
    }

    /// Every link with the same static radii `radii` and no bound from the configuration: for
    /// solids, such as the meshes' parts, that reach beyond the segments.
    pub fn uniform(radii: [f64; DOF]) -> Self {
        LinkSweeps {
            points: [radii; CONTROL_POINT_COUNT],
            links: [radii; LINKS.len()],
            from_configuration: false,
        }
    }

    /// Per link, per joint, the static radius: how far the link moves per radian of that
    /// joint at most.
    pub fn link_radii(&self) -> &[[f64; DOF]; LINKS.len()] {
        &self.links
    }

    /// Per link, how far (metres) it moves over the joint-space motion `delta` at most, by the
    /// static radii.
    pub fn travel(&self, delta: &JointVector) -> [f64; LINKS.len()] {
        self.links
            .map(|radii| (0..DOF).map(|j| delta[j].abs() * radii[j]).sum())
    }

    /// The bounds along the motion `delta`.
    pub fn along(&self, delta: &JointVector) -> MotionSweeps<'_> {
        let rates: [f64; DOF] = std::array::from_fn(|j| delta[j].abs());
        MotionSweeps {
            sweeps: self,
            rates,
            whole: self.travel(delta),
            growth: self.points.map(|radii| growth(&rates, &radii)),
        }
    }
}

/// [`LinkSweeps`] along one motion.
#[derive(Debug, Clone, Copy)]
pub struct MotionSweeps<'a> {
    sweeps: &'a LinkSweeps,
    rates: [f64; DOF],
    /// Per link, `S`: how far it moves over the whole motion at most.
    whole: [f64; LINKS.len()],
    /// Per control point, `B`.
    growth: [f64; CONTROL_POINT_COUNT],
}

impl MotionSweeps<'_> {
    /// Per link, how far (metres) it moves over the whole motion at most.
    pub fn whole(&self) -> &[f64; LINKS.len()] {
        &self.whole
    }

    /// The largest fraction of the whole motion, from `arm` on it, over which no link moves
    /// as far as its entry of `distances`; infinite when no link moves. When the static bound
    /// alone already allows `remaining` (what is left of the motion), that is the answer and
    /// the configuration's bound, which costs the axis distances, is not taken.
    pub fn advance(&self, arm: &ArmState, distances: &[f64; LINKS.len()], remaining: f64) -> f64 {
        let static_bound: [f64; LINKS.len()] =
            std::array::from_fn(|link| distances[link] / self.whole[link]);
        let static_only = (0..LINKS.len())
            .filter(|&link| self.whole[link] > 0.0)
            .map(|link| static_bound[link])
            .fold(f64::INFINITY, f64::min);
        if static_only >= remaining || !self.sweeps.from_configuration {
            return static_only;
        }
        let from_here: [f64; CONTROL_POINT_COUNT] = arm.axis_speeds(&self.rates);
        let within =
            |point: usize, d: f64| fraction_within(from_here[point], self.growth[point], d);
        (0..LINKS.len())
            .filter(|&link| self.whole[link] > 0.0)
            .map(|link| {
                let d = distances[link];
                let ends = within(LINKS[link].from, d).min(within(LINKS[link].to, d));
                static_bound[link].max(ends)
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Per link, the larger of its ends' speed bound `A` at `arm` and the larger of their
    /// growths `B`: over a fraction `h` of the motion from `arm`, no point of the link moves
    /// farther than `h·A + h²·B`. `None` where the bound from the configuration does not
    /// apply ([`LinkSweeps::uniform`]).
    pub fn link_speeds(&self, arm: &ArmState) -> Option<[(f64, f64); LINKS.len()]> {
        if !self.sweeps.from_configuration {
            return None;
        }
        let speeds: [f64; CONTROL_POINT_COUNT] = arm.axis_speeds(&self.rates);
        Some(std::array::from_fn(|link| {
            let (a, b) = (LINKS[link].from, LINKS[link].to);
            (speeds[a].max(speeds[b]), self.growth[a].max(self.growth[b]))
        }))
    }
}

/// `B = Σ_j |Δq_j| Σ_{k>j} |Δq_k| R_k` for joint rates `rates` (`|Δq_j|`) and static radii
/// `radii` (`R_k`): how fast the speed bound `A` taken where a step starts can grow along
/// the motion. Summed from the last joint back; [`crate::collision::pair_sweep`]
/// takes it per self-collision pair too.
pub fn growth(rates: &[f64; DOF], radii: &[f64; DOF]) -> f64 {
    let (mut growth, mut later) = (0.0, 0.0);
    for j in (0..DOF).rev() {
        growth += rates[j] * later;
        later += rates[j] * radii[j];
    }
    growth
}

/// The least fraction `h` of a motion over which `h·A + h²·B` reaches `distance`:
/// `2d / (A + √(A² + 4Bd))`; infinite where nothing moves (a point that does not move at
/// all cannot reach anything).
pub fn fraction_within(speed: f64, growth: f64, distance: f64) -> f64 {
    let denominator = speed + (speed * speed + 4.0 * growth * distance).sqrt();
    if denominator > 0.0 {
        2.0 * distance / denominator
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::forward_kinematics;
    use crate::robot::kinematics::sweep_radii;
    use rand::{RngExt, SeedableRng};

    /// Along random motions (every other one turning a single joint), from a random point on
    /// them, no point of a link's segment moves as far as the distance it was given within
    /// the advance, nor farther than the static bound over the whole motion; the static radii
    /// never exceed the whole arm's, and the bound from the configuration is often tighter.
    #[test]
    fn no_link_point_moves_its_distance_within_the_advance() {
        let sweeps = LinkSweeps::segments();
        let arm_wide = sweep_radii();
        for (link, radii) in sweeps.link_radii().iter().enumerate() {
            for j in 0..DOF {
                assert!(radii[j] <= arm_wide[j], "link {link}, joint {}", j + 1);
            }
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        let (mut tighter, mut motions) = (0, 0);
        for motion in 0..400 {
            let from = JointVector::from_fn(|_, _| rng.random_range(-2.8..=2.8));
            let mut delta = JointVector::from_fn(|_, _| rng.random_range(-1.5..=1.5));
            if motion % 2 == 1 {
                let joint = rng.random_range(0..DOF);
                delta = JointVector::from_fn(|j, _| if j == joint { delta[j] } else { 0.0 });
            }
            let along = sweeps.along(&delta);
            let t0 = rng.random_range(0.0..0.9);
            let start = forward_kinematics(&(from + delta * t0));
            let distances: [f64; LINKS.len()] =
                std::array::from_fn(|_| rng.random_range(0.0005..0.2));
            let advance = along.advance(&start, &distances, f64::INFINITY);
            motions += 1;
            let static_only = (0..LINKS.len())
                .filter(|&link| along.whole()[link] > 0.0)
                .map(|link| distances[link] / along.whole()[link])
                .fold(f64::INFINITY, f64::min);
            assert!(advance >= static_only);
            tighter += usize::from(advance > 1.2 * static_only);
            for k in 1..=200 {
                let h = advance.min(2.0) * k as f64 / 200.0;
                let arm = forward_kinematics(&(from + delta * (t0 + h)));
                for (link, &distance) in distances.iter().enumerate() {
                    let (a, b) = (LINKS[link].from, LINKS[link].to);
                    for s in [0.0, 0.3, 0.5, 1.0] {
                        let point = |arm: &ArmState| arm.points[a] * (1.0 - s) + arm.points[b] * s;
                        let moved = (point(&arm) - point(&start)).norm();
                        assert!(
                            moved <= along.whole()[link] * h + 1e-12,
                            "link {link} moved {moved} in {h} of the motion"
                        );
                        if h <= advance {
                            assert!(
                                moved <= distance + 1e-12,
                                "link {link} moved {moved} > {distance} within {advance}"
                            );
                        }
                    }
                }
            }
        }
        assert!(
            tighter * 4 >= motions,
            "the configuration's bound was tighter in {tighter} of {motions} motions"
        );
    }

    #[test]
    fn uniform_radii_give_the_static_bound_alone() {
        let radii = sweep_radii();
        let sweeps = LinkSweeps::uniform(radii);
        let delta = JointVector::from([0.3, -0.2, 0.1, 0.4, -0.5, 0.2, 0.1]);
        let along = sweeps.along(&delta);
        let whole: f64 = (0..DOF).map(|j| delta[j].abs() * radii[j]).sum();
        let arm = forward_kinematics(&JointVector::zeros());
        let advance = along.advance(&arm, &[0.01; LINKS.len()], f64::INFINITY);
        assert!((advance - 0.01 / whole).abs() <= 1e-15 * advance);
    }
}
