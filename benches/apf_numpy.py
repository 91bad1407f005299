"""The baseline of `cargo bench --bench core`: the same potential-field iteration and plan in
numpy, as the course's Python lab writes them, timed in the same run as the Rust core.

benches/core.rs writes one JSON document on stdin: the field's parameters, the joint limits,
the problems whose single iteration is timed, and the problem planned whole. This script
prints one JSON document on stdout: numpy's version, the median seconds of one iteration per
problem, and the median seconds, status, iteration count and random walks of the whole plan.

The method is the Rust core's (report §2, with the conic attraction scaled by d·ζ and the
course's 10 control points and 8 link segments): forward kinematics, the points'
linear-velocity Jacobians, attractive and repulsive forces, τ = Σ J_v,iᵀ F_i, the step
α τ/‖τ‖ clamped to the joint limits, and the report's local-minimum test with random walks.
numpy works over the 10 points at once and loops over the boxes, as the course's
`compute_forces` does. Two differences favour numpy: the collision check is the course's
slab test (`lib/detectCollision.py`) of the new configuration's links, where the Rust core
checks the whole swept motion, and there is no self-collision check. The random walks draw
from numpy's generator, so a plan that needs walks takes another path than the Rust one;
the printed counts say whether it did.

Timing: like the Rust bench, the median of 31 batches, each repeating the call for about
10 ms (a plan: the median of a few runs).
"""

import json
import sys
import time

import numpy as np

# The course's standard-DH table (a, d, sin α, cos α, θ offset), as crates/core's `DH`.
DH = [
    (0.0, 0.333, -1.0, 0.0, 0.0),
    (0.0, 0.0, 1.0, 0.0, 0.0),
    (0.0825, 0.316, 1.0, 0.0, 0.0),
    (-0.0825, 0.0, -1.0, 0.0, 0.0),
    (0.0, 0.384, 1.0, 0.0, 0.0),
    (0.088, 0.0, 1.0, 0.0, 0.0),
    (0.0, 0.21, 0.0, 1.0, -np.pi / 4),
]
# Control points: the DH frame each is fixed in, and its offset there (crates/core's `MOUNTS`).
MOUNT_FRAMES = np.array([0, 1, 2, 3, 4, 5, 6, 7, 7, 7])
MOUNT_OFFSETS = np.array(
    [
        [0.0, 0.0, 0.141],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.195],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.125],
        [0.0, 0.0, -0.015],
        [0.0, 0.0, 0.051],
        [0.0, 0.1, -0.105],
        [0.0, -0.1, -0.105],
        [0.0, 0.0, 0.0],
    ]
)
# The link segments between control points (crates/core's `LINKS`).
LINK_FROM = np.array([0, 1, 2, 3, 4, 5, 6, 7])
LINK_TO = np.array([1, 2, 3, 4, 5, 6, 9, 8])
BATCHES = 31
PLAN_RUNS = 5
WALK_ATTEMPTS = 20


class Arm:
    """The arm at one configuration: its DH frames and control points."""

    def __init__(self, q):
        self.q = q
        frames = [np.eye(4)]
        for (a, d, sa, ca, offset), angle in zip(DH, q):
            ct, st = np.cos(angle + offset), np.sin(angle + offset)
            step = np.array(
                [
                    [ct, -st * ca, st * sa, a * ct],
                    [st, ct * ca, -ct * sa, a * st],
                    [0.0, sa, ca, d],
                    [0.0, 0.0, 0.0, 1.0],
                ]
            )
            frames.append(frames[-1] @ step)
        frames = np.array(frames)
        self.origins = frames[:, :3, 3]
        self.axes = frames[:, :3, 2]
        mounts = frames[MOUNT_FRAMES]
        self.points = np.einsum("pij,pj->pi", mounts[:, :3, :3], MOUNT_OFFSETS) + mounts[:, :3, 3]

    def jacobians(self):
        """The 3×7 linear-velocity Jacobian of every point: z_j × (p − o_j) for the joints
        that move it."""
        jac = np.zeros((len(self.points), 3, 7))
        for j in range(7):
            moved = MOUNT_FRAMES > j
            jac[moved, :, j] = np.cross(self.axes[j], self.points[moved] - self.origins[j])
        return jac


def attractive_forces(points, targets, gain, threshold):
    offset = points - targets
    distance = np.linalg.norm(offset, axis=1)
    scale = np.where(distance > threshold, threshold * gain / np.maximum(distance, 1e-300), gain)
    return -offset * scale[:, None]


def repulsive_forces(points, box, gain, influence):
    """Eq. 10-11 for one box: η (1/ρ − 1/ρ0) (1/ρ²) away from the box's closest point, zero
    beyond ρ0 and on or inside the box."""
    closest = np.clip(points, box[:3], box[3:])
    away = points - closest
    rho = np.linalg.norm(away, axis=1)
    active = (rho > 0.0) & (rho < influence)
    safe = np.where(active, rho, 1.0)
    magnitude = np.where(active, gain * (1.0 / safe - 1.0 / influence) / safe**3, 0.0)
    return away * magnitude[:, None]


def collides(arm, boxes):
    """The course's slab test of every link segment against every box; touching counts."""
    start, end = arm.points[LINK_FROM], arm.points[LINK_TO]
    direction = end - start
    direction = np.where(direction == 0.0, 0.001, direction)
    for box in boxes:
        t1 = (box[:3] - start) / direction
        t2 = (box[3:] - start) / direction
        enter = np.minimum(t1, t2).max(axis=1)
        leave = np.maximum(t1, t2).min(axis=1)
        if np.any((enter <= leave) & (leave >= 0.0) & (enter <= 1.0)):
            return True
    return False


class Field:
    def __init__(self, params, limits, boxes, goal):
        self.p = params
        self.lower = np.array(limits["lower"])
        self.upper = np.array(limits["upper"])
        self.boxes = [np.array(b) for b in boxes]
        self.goal = np.array(goal)
        self.goal_points = Arm(self.goal).points
        self.zeta = np.array(params["attractive_gain"])
        self.eta = np.array(params["repulsive_gain"])

    def step(self, arm):
        """One gradient step from `arm`: the next configuration's arm."""
        p = self.p
        forces = attractive_forces(arm.points, self.goal_points, self.zeta, p["conic_threshold"])
        for box in self.boxes:
            forces += repulsive_forces(arm.points, box, self.eta, p["influence_distance"])
        torque = np.einsum("pij,pi->j", arm.jacobians(), forces)
        norm = np.linalg.norm(torque)
        q = arm.q + torque * (p["step_size"] / norm) if norm > 0.0 else arm.q
        return Arm(np.clip(q, self.lower, self.upper))

    def iterate(self, arm):
        """One iteration as the Rust bench times it: the step and its collision check."""
        arm = self.step(arm)
        return arm, collides(arm, self.boxes)

    def plan(self, start, rng):
        """The whole plan: (status, iterations, random walks)."""
        p = self.p
        arm = Arm(np.array(start))
        recent = []
        iterations = walks = 0
        while True:
            if np.linalg.norm(arm.q - self.goal) < p["tolerance"]:
                return ("collision" if collides(Arm(self.goal), self.boxes) else "reached",
                        iterations, walks)
            if iterations >= p["max_iterations"]:
                return "max_iterations", iterations, walks
            iterations += 1
            arm, hit = self.iterate(arm)
            if hit:
                return "collision", iterations, walks
            recent = (recent + [arm.q])[-4:]
            if len(recent) == 4 and all(
                np.linalg.norm(later - recent[0]) < p["minimum_progress"] for later in recent[1:]
            ):
                if walks >= p["max_random_walks"]:
                    return "local_minimum", iterations, walks
                arm = self.random_walk(arm, rng)
                if arm is None:
                    return "local_minimum", iterations, walks
                walks += 1
                recent = []

    def random_walk(self, arm, rng):
        size = self.p["walk_size"]
        for _ in range(WALK_ATTEMPTS):
            landed = Arm(np.clip(arm.q + rng.uniform(-size, size, 7), self.lower, self.upper))
            if not collides(landed, self.boxes):
                return landed
        return None


def median_seconds(call):
    """The Rust bench's protocol: calibrate for 20 ms, then the median of 31 batches."""
    started = time.perf_counter()
    calibration = 0
    while time.perf_counter() - started < 0.02:
        call()
        calibration += 1
    per_batch = max(calibration // 2, 1)
    samples = []
    for _ in range(BATCHES):
        t = time.perf_counter()
        for _ in range(per_batch):
            call()
        samples.append((time.perf_counter() - t) / per_batch)
    return float(np.median(samples))


def main():
    job = json.load(sys.stdin)
    limits, params = job["limits"], job["params"]
    iterations = {}
    for problem in job["iterations"]:
        field = Field(params, limits, problem["boxes"], problem["goal"])
        arm = Arm(np.array(problem["start"]))
        iterations[problem["name"]] = median_seconds(lambda: field.iterate(arm))
    whole = job["plan"]
    field = Field(params, limits, whole["boxes"], whole["goal"])
    runs = []
    for _ in range(PLAN_RUNS):
        rng = np.random.default_rng(0)
        t = time.perf_counter()
        status, count, walks = field.plan(whole["start"], rng)
        runs.append(time.perf_counter() - t)
    json.dump(
        {
            "numpy": np.__version__,
            "iterations": iterations,
            "plan": {
                "seconds": float(np.median(runs)),
                "status": status,
                "iterations": count,
                "random_walks": walks,
            },
        },
        sys.stdout,
    )


if __name__ == "__main__":
    main()
