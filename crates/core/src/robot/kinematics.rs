//! Forward kinematics of the control points and their linear-velocity Jacobians.
//!
//! # Behaviour
//! [`forward_kinematics`] chains the standard-DH transforms of [`DH`] and places each control
//! point from its [`MOUNTS`] entry. Column `j` of a point's Jacobian is
//! `z_{j-1} × (p − o_{j-1})` for the joints that move the point, and zero for the others.
//!
//! # Cost
//! One call is the seven joints' sines and cosines on two four-lane SIMD vectors, seven
//! rotation/translation updates and ten point placements, all on the stack, compiled for
//! AVX2 where the CPU has it, with the sines' AVX2 kernel inlined and no second CPU test:
//! 732 → 643 instructions a call with the sines (callgrind, 50,275 calls), 51 → 48 ns one
//! call compiled for AVX (`cargo bench --bench planners -- query`, medians of six rounds
//! side by side, record `2026-12-24-planners-side-by-side-fk`), 49.5 → 48 ns with the
//! kernel inlined (record `2026-12-24-planners-side-by-side-sines`). Lanes of their own
//! (each axis and origin one four-lane vector) cost more, 650 instructions without the
//! sines: moving the columns between lanes and nalgebra's vectors outweighed the arithmetic
//! saved.
//! [`ArmState::jacobian_transpose_times`] maps ten forces to joint torques with at most 70
//! cross products and never builds the 3×7 matrices.

use super::link_frames::{FLANGE_OFFSET, FRANKA_LINK_COUNT, HAND, LinkFrames};
use super::panda::{CONTROL_POINT_COUNT, ControlPoint, DH, DOF, JointVector, MOUNTS};
use super::sin_cos::sin_cos8;
#[cfg(target_arch = "x86_64")]
use super::sin_cos::sin_cos8_with_avx2;
use nalgebra::{Matrix3, SMatrix, Vector3};

/// A point's linear-velocity Jacobian: world-frame velocity per joint rate.
pub type PointJacobian = SMatrix<f64, 3, DOF>;

/// The arm at one configuration: every DH frame and every control point, in the base frame.
#[derive(Debug, Clone, Copy)]
pub struct ArmState {
    /// Control point positions in [`super::CONTROL_POINT_NAMES`] order, metres.
    pub points: [Vector3<f64>; CONTROL_POINT_COUNT],
    /// Origins of DH frames 0 (base) to 7 (end effector).
    origins: [Vector3<f64>; DOF + 1],
    /// Rotations of DH frames 0 to 7; column 2 is the frame's z axis, the axis of the next joint.
    rotations: [Matrix3<f64>; DOF + 1],
}

/// [`axis_speeds_on_lanes`] compiled for AVX.
///
/// # Safety
/// The CPU must have AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn axis_speeds_with_avx(arm: &ArmState, rates: &[f64; DOF]) -> [f64; CONTROL_POINT_COUNT] {
    axis_speeds_on_lanes(arm, rates)
}

/// Lanes of [`axis_speeds_on_lanes`]: the control points and two padding lanes, three AVX
/// registers of four.
const POINT_LANES: usize = 12;
const _: () = assert!(CONTROL_POINT_COUNT <= POINT_LANES);

/// Per joint, the bits of each point lane's term kept (all ones) where the joint moves the
/// point, and none elsewhere.
const MOVED: [[u64; POINT_LANES]; DOF] = {
    let mut table = [[0; POINT_LANES]; DOF];
    let mut joint = 0;
    while joint < DOF {
        let mut point = 0;
        while point < CONTROL_POINT_COUNT {
            if joint < MOUNTS[point].frame {
                table[joint][point] = u64::MAX;
            }
            point += 1;
        }
        joint += 1;
    }
    table
};

/// [`ArmState::axis_speeds`] for the target its caller is compiled for: plain loops over
/// lane arrays, which the compiler turns into vector instructions, and the arithmetic of
/// nalgebra's `cross` and `norm` in their order. The lanes hold the control points, so the
/// loop runs over the joints: each joint's axis and origin are one broadcast, and each
/// point's sum gains the joints' terms in joint order, `-0.0` where the joint does not move
/// the point (adding it leaves every sum's bits as they are).
#[inline(always)]
fn axis_speeds_on_lanes(arm: &ArmState, rates: &[f64; DOF]) -> [f64; CONTROL_POINT_COUNT] {
    let mut points = [[0.0; POINT_LANES]; 3];
    for (lane, point) in arm.points.iter().enumerate() {
        for k in 0..3 {
            points[k][lane] = point[k];
        }
    }
    let mut sums = [-0.0; POINT_LANES];
    for (joint, &rate) in rates.iter().enumerate() {
        let (axis, origin) = (arm.rotations[joint].column(2), arm.origins[joint]);
        let (x, y, z) = (axis[0], axis[1], axis[2]);
        let moved = &MOVED[joint];
        for lane in 0..POINT_LANES {
            let d = [
                points[0][lane] - origin[0],
                points[1][lane] - origin[1],
                points[2][lane] - origin[2],
            ];
            let cross = [
                y * d[2] - z * d[1],
                z * d[0] - x * d[2],
                x * d[1] - y * d[0],
            ];
            let squared = cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2];
            let term = (rate * squared.sqrt()).to_bits();
            let sign = (-0.0f64).to_bits();
            sums[lane] += f64::from_bits((term & moved[lane]) | (sign & !moved[lane]));
        }
    }
    std::array::from_fn(|point| sums[point])
}

/// Computes every frame and control point of the arm at `q`. On x86-64 CPUs with AVX2 the
/// arithmetic runs compiled for AVX2 (three-operand instructions: the same operations in the
/// same order without the register copies two-operand SSE needs) with the sines' AVX2
/// kernel inlined, elsewhere for the build's target; a test checks that both give the same
/// bits.
pub fn forward_kinematics(q: &JointVector) -> ArmState {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2.
        return unsafe { forward_kinematics_with_avx2(q) };
    }
    chain_frames(q, sin_cos8)
}

/// [`chain_frames`] compiled for AVX2, with [`sin_cos8_with_avx2`].
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn forward_kinematics_with_avx2(q: &JointVector) -> ArmState {
    // SAFETY: the CPU has AVX2, as this function's caller guarantees.
    chain_frames(q, |angles| unsafe { sin_cos8_with_avx2(angles) })
}

/// [`forward_kinematics`] for the target its caller is compiled for, with the joints' sines
/// and cosines from `sin_cos` (eight angles at a time, as [`sin_cos8`] takes them): the DH
/// frames chained joint by joint, then the control points placed on them.
#[inline(always)]
fn chain_frames(q: &JointVector, sin_cos: impl Fn([f64; 8]) -> ([f64; 8], [f64; 8])) -> ArmState {
    let mut origins = [Vector3::zeros(); DOF + 1];
    let mut rotations = [Matrix3::identity(); DOF + 1];
    let (sines, cosines) = joint_sin_cos(q, sin_cos);
    for (i, row) in DH.iter().enumerate() {
        let (sin_theta, cos_theta) = (sines[i], cosines[i]);
        let r = &rotations[i];
        let x = r.column(0) * cos_theta + r.column(1) * sin_theta;
        let y = r.column(1) * cos_theta - r.column(0) * sin_theta;
        let z = r.column(2).into_owned();
        // The course's rows have a = 0, d = 0 or α = ±π/2 (cos α = 0, sin α = ±1) exactly:
        // those terms vanish or are a signed copy, and are not computed.
        origins[i + 1] = match (row.a == 0.0, row.d == 0.0) {
            (true, true) => origins[i],
            (true, false) => origins[i] + z * row.d,
            (false, true) => origins[i] + x * row.a,
            (false, false) => origins[i] + x * row.a + z * row.d,
        };
        let (turned_y, turned_z) = if row.cos_alpha == 0.0 {
            (z * row.sin_alpha, -(y * row.sin_alpha))
        } else {
            (
                y * row.cos_alpha + z * row.sin_alpha,
                z * row.cos_alpha - y * row.sin_alpha,
            )
        };
        rotations[i + 1] = Matrix3::from_columns(&[x, turned_y, turned_z]);
    }
    // A plain loop: `array::from_fn` was left as a call inside the AVX function.
    let mut points = [Vector3::zeros(); CONTROL_POINT_COUNT];
    for (point, mount) in points.iter_mut().zip(&MOUNTS) {
        *point = origins[mount.frame] + rotations[mount.frame] * mount.offset;
    }
    ArmState {
        points,
        origins,
        rotations,
    }
}

/// The sine and cosine of every joint's DH angle `θ_i = q_i + offset_i`, four joints per SIMD
/// instruction ([`sin_cos8`]: `wide`'s algorithm, in AVX2 where the CPU has it, within
/// 2 × `f64::EPSILON` of the scalar ones, which a test holds it to): one call of the scalar
/// `sin_cos` per joint was two fifths of the forward kinematics' instructions (callgrind).
#[inline(always)]
fn joint_sin_cos(
    q: &JointVector,
    sin_cos: impl Fn([f64; 8]) -> ([f64; 8], [f64; 8]),
) -> ([f64; DOF], [f64; DOF]) {
    let angles = std::array::from_fn(|i| {
        if i < DOF {
            q[i] + DH[i].theta_offset
        } else {
            0.0
        }
    });
    let (sines, cosines) = sin_cos(angles);
    let joints = |values: [f64; 8]| std::array::from_fn(|i| values[i]);
    (joints(sines), joints(cosines))
}

impl ArmState {
    /// The end-effector pose: rotation and position in the base frame.
    pub fn end_effector(&self) -> (Matrix3<f64>, Vector3<f64>) {
        (self.rotations[DOF], self.origins[DOF])
    }

    /// Franka's link frames at this configuration (what
    /// [`super::link_frames::link_frames`] computes from Franka's joint origins), derived
    /// from the standard-DH frames without trigonometry.
    ///
    /// Franka's link `i` is the modified-DH frame on joint `i`'s axis: it has the rotation of
    /// standard frame `i` turned back by `−α_i` about x (for `α_i` = ±π/2 a signed swap of
    /// the y and z columns) and sits on standard frame `i − 1`'s z axis at that row's `d`.
    /// The course's row 7 folds Franka's flange (0.107 m) and hand (0.103 m, turned by −π/4)
    /// into one `d` of 0.21 m and one θ offset of −π/4, so link 7 sits at standard frame 6's
    /// origin turned back by +π/4, and the hand is standard frame 7's rotation at 0.107 m
    /// along link 7's axis.
    pub fn franka_frames(&self) -> LinkFrames {
        let mut rotations = [Matrix3::identity(); FRANKA_LINK_COUNT];
        let mut origins = [Vector3::zeros(); FRANKA_LINK_COUNT];
        for link in 1..DOF {
            let row = &DH[link - 1];
            let r = &self.rotations[link];
            let (x, y, z) = (r.column(0), r.column(1), r.column(2));
            let s = row.sin_alpha;
            rotations[link] = Matrix3::from_columns(&[
                x.into_owned(),
                y * row.cos_alpha - z * s,
                y * s + z * row.cos_alpha,
            ]);
            origins[link] = self.origins[link - 1] + self.rotations[link - 1].column(2) * row.d;
        }
        // Link 7: standard frame 7 turned back by the hand's −π/4 (a rotation about z).
        let r7 = &self.rotations[DOF];
        let (c, s) = (
            std::f64::consts::FRAC_1_SQRT_2,
            std::f64::consts::FRAC_1_SQRT_2,
        );
        let (x, y) = (r7.column(0), r7.column(1));
        rotations[DOF] =
            Matrix3::from_columns(&[x * c + y * s, y * c - x * s, r7.column(2).into_owned()]);
        origins[DOF] = self.origins[DOF - 1];
        rotations[HAND] = *r7;
        origins[HAND] = origins[DOF] + r7.column(2) * FLANGE_OFFSET;
        LinkFrames { rotations, origins }
    }

    /// The 3×7 linear-velocity Jacobian of one control point.
    pub fn jacobian(&self, point: ControlPoint) -> PointJacobian {
        let mut jac = PointJacobian::zeros();
        let p = self.points[point];
        for j in 0..MOUNTS[point].frame {
            let axis = self.rotations[j].column(2);
            jac.set_column(j, &axis.cross(&(p - self.origins[j])));
        }
        jac
    }

    /// How fast each control point can move here when each joint `j` turns at `rates[j]`
    /// (non-negative): `Σ_j rates[j] · D_j` over the joints that move it, `D_j` its distance
    /// from joint `j`'s axis (the norm of its Jacobian's column), without building the
    /// Jacobian. The points lie on lanes (twelve: the ten points and two padding lanes) and
    /// gain one joint's terms at a time, in joint order. On x86-64 CPUs with AVX the lanes run
    /// compiled for AVX, elsewhere for the build's target; a test checks that both give the
    /// bits of nalgebra's `cross` and `norm` one joint at a time.
    pub fn axis_speeds(&self, rates: &[f64; DOF]) -> [f64; CONTROL_POINT_COUNT] {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX.
            return unsafe { axis_speeds_with_avx(self, rates) };
        }
        axis_speeds_on_lanes(self, rates)
    }

    /// The 6×7 geometric Jacobian of the end effector (linear rows on top), as the course's
    /// `calcJacobian` returns it.
    pub fn end_effector_jacobian(&self) -> SMatrix<f64, 6, DOF> {
        let linear = self.jacobian(CONTROL_POINT_COUNT - 1);
        let mut full = SMatrix::<f64, 6, DOF>::zeros();
        for j in 0..DOF {
            full.fixed_view_mut::<3, 1>(0, j)
                .copy_from(&linear.column(j));
            full.fixed_view_mut::<3, 1>(3, j)
                .copy_from(&self.rotations[j].column(2));
        }
        full
    }

    /// Joint torques `τ = Σ_i J_v,iᵀ F_i` for one force per control point.
    ///
    /// Uses `τ_j = z_{j-1} · Σ_i (p_i − o_{j-1}) × F_i` over the points joint `j` moves.
    pub fn jacobian_transpose_times(
        &self,
        forces: &[Vector3<f64>; CONTROL_POINT_COUNT],
    ) -> JointVector {
        let mut torque = JointVector::zeros();
        for j in 0..DOF {
            let origin = self.origins[j];
            let mut moment = Vector3::zeros();
            for (p, force) in forces.iter().enumerate() {
                if MOUNTS[p].frame > j {
                    moment += (self.points[p] - origin).cross(force);
                }
            }
            torque[j] = self.rotations[j].column(2).dot(&moment);
        }
        torque
    }
}

/// For each joint, an upper bound on the distance from its axis to any point of the arm it
/// moves (control points and the links between them).
///
/// A joint-space motion `Δq` therefore moves no arm point farther than
/// `Σ_j |Δq_j| · sweep_radii()[j]`, which is what lets a motion check step safely by the
/// clearance. The bound follows the chain of DH origins, whose spacings do not depend on `q`.
pub fn sweep_radii() -> [f64; DOF] {
    sweep_radii_of(|_| true)
}

/// [`sweep_radii`] for one control point alone: per joint, an upper bound on the point's
/// distance from its axis at any configuration, zero for the joints that do not move it.
pub fn point_sweep_radii(point: ControlPoint) -> [f64; DOF] {
    sweep_radii_of(|p| p == point)
}

/// Per joint, the bound of [`sweep_radii`] over the control points `counted` picks.
fn sweep_radii_of(counted: impl Fn(usize) -> bool) -> [f64; DOF] {
    let arm = forward_kinematics(&JointVector::zeros());
    let spacing: [f64; DOF] = std::array::from_fn(|k| (arm.origins[k + 1] - arm.origins[k]).norm());
    std::array::from_fn(|j| {
        MOUNTS
            .iter()
            .enumerate()
            .filter(|&(p, m)| counted(p) && m.frame > j)
            .map(|(_, m)| spacing[j..m.frame].iter().sum::<f64>() + m.offset.norm())
            .fold(0.0, f64::max)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// One control point's axis speed one joint at a time with nalgebra, as
    /// [`ArmState::axis_speeds`] computed it before it took lanes.
    fn axis_speed(arm: &ArmState, point: ControlPoint, rates: &[f64; DOF]) -> f64 {
        let p = arm.points[point];
        (0..MOUNTS[point].frame)
            .map(|j| {
                let axis = arm.rotations[j].column(2);
                rates[j] * axis.cross(&(p - arm.origins[j])).norm()
            })
            .sum()
    }

    #[test]
    fn the_axis_speeds_on_lanes_have_the_bits_of_one_joint_at_a_time_on_both_backends() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
        for _ in 0..5_000 {
            let q = JointVector::from_fn(|_, _| rng.random_range(-2.9..=2.9));
            let rates: [f64; DOF] = std::array::from_fn(|_| rng.random_range(0.0..=3.0));
            let arm = forward_kinematics(&q);
            let speeds = arm.axis_speeds(&rates);
            assert_eq!(speeds, axis_speeds_on_lanes(&arm, &rates));
            for (point, speed) in speeds.iter().enumerate() {
                let one_at_a_time = axis_speed(&arm, point, &rates);
                assert_eq!(
                    speed.to_bits(),
                    one_at_a_time.to_bits(),
                    "point {point} at {q:?}"
                );
            }
        }
    }

    #[test]
    fn the_forward_kinematics_have_the_same_bits_on_both_backends() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let bits = |vectors: &[f64]| vectors.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        let flat = |arm: &ArmState| {
            let mut all: Vec<f64> = arm.points.iter().flat_map(|p| p.iter().copied()).collect();
            all.extend(arm.origins.iter().flat_map(|o| o.iter().copied()));
            all.extend(arm.rotations.iter().flat_map(|r| r.iter().copied()));
            bits(&all)
        };
        for _ in 0..5_000 {
            let q = JointVector::from_fn(|_, _| rng.random_range(-2.9..=2.9));
            assert_eq!(
                flat(&forward_kinematics(&q)),
                flat(&chain_frames(&q, sin_cos8)),
                "at {q:?}"
            );
        }
    }

    /// The lanes' sines and cosines are the scalar ones to within two units in the last place
    /// of 1, over angles well beyond every joint's range.
    #[test]
    fn the_joint_sines_and_cosines_are_the_scalar_ones() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let tolerance = 2.0 * f64::EPSILON;
        for _ in 0..10_000 {
            let q = JointVector::from_fn(|_, _| rng.random_range(-7.0..=7.0));
            let (sines, cosines) = joint_sin_cos(&q, sin_cos8);
            for i in 0..DOF {
                let (sine, cosine) = (q[i] + DH[i].theta_offset).sin_cos();
                assert!(
                    (sines[i] - sine).abs() <= tolerance,
                    "sin of joint {i} at {q}"
                );
                assert!(
                    (cosines[i] - cosine).abs() <= tolerance,
                    "cos of joint {i} at {q}"
                );
            }
        }
    }
}
