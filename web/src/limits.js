// Joint limits from the GET /v1/robot document, in the one shape the page uses. The robot
// document may change shape (robot profiles), so this is the only place that reads it.

/**
 * @returns {{lower: number[], upper: number[], velocity: number[], acceleration: number[]}}
 */
export function jointLimits(robotDocument) {
  const limits = robotDocument.joint_limits;
  return {
    lower: limits.lower,
    upper: limits.upper,
    velocity: limits.velocity,
    acceleration: limits.acceleration,
  };
}
