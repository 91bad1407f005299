// Joint limits from the GET /v1/robot document, in the one shape the page uses. The robot
// document's shape belongs to the service (robot profiles were added to it), so this is the
// only place that reads it.

/** The robot profiles a plan may ask for, the default first. */
export function profileNames(robotDocument) {
  return (robotDocument.profiles ?? [robotDocument]).map((profile) => profile.name);
}

/**
 * The limits of one profile (the document's own when it lists no such profile).
 * @returns {{lower: number[], upper: number[], velocity: number[], acceleration: number[]}}
 */
export function jointLimits(robotDocument, profile = robotDocument.name) {
  const chosen = (robotDocument.profiles ?? []).find((p) => p.name === profile) ?? robotDocument;
  const limits = chosen.joint_limits;
  return {
    lower: limits.lower,
    upper: limits.upper,
    velocity: limits.velocity,
    acceleration: limits.acceleration,
  };
}
