// Obstacles to draw for a map typed or uploaded into the form, before the service has seen
// it: course boxes, and the JSON forms (boxes, posed objects, MoveIt collision objects).
// Lenient on purpose: the service parses strictly and its problem answer names the line;
// the preview only draws what it can read.

const BLOCK = /^\s*block\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$/;

/** The `block` lines of course map text that carry six numbers. */
export function boxesFromCourseText(text) {
  return text.split('\n')
    .map((line) => BLOCK.exec(line))
    .filter(Boolean)
    .map((match) => match.slice(1).map(Number))
    .filter(isBox);
}

/**
 * The obstacles of a JSON map: an array of six-number boxes, {"boxes": [...]},
 * {"objects": [...]} or {"collision_objects": [...]}; none when the text is no such JSON.
 * Each obstacle is {type: 'box' | 'cylinder' | 'sphere', size | height + radius | radius,
 * position [x, y, z], orientation [x, y, z, w]}; course boxes become unturned boxes.
 */
export function obstaclesFromJson(text) {
  let value;
  try {
    value = JSON.parse(text);
  } catch {
    return [];
  }
  if (Array.isArray(value)) return value.filter(isBox).map(boxObstacle);
  if (value === null || typeof value !== 'object') return [];
  if (Array.isArray(value.boxes)) return value.boxes.filter(isBox).map(boxObstacle);
  if (Array.isArray(value.objects)) return value.objects.map(objectObstacle).filter(Boolean);
  if (Array.isArray(value.collision_objects)) return value.collision_objects.flatMap(moveitObstacles);
  return [];
}

/** A course box [x_min, y_min, z_min, x_max, y_max, z_max] as an unturned box. */
export function boxObstacle([x0, y0, z0, x1, y1, z1]) {
  return {
    type: 'box',
    size: [x1 - x0, y1 - y0, z1 - z0],
    position: [(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2],
    orientation: IDENTITY,
  };
}

const IDENTITY = [0, 0, 0, 1];

function isVector(value, length) {
  return Array.isArray(value) && value.length === length && value.every(Number.isFinite);
}

/** An `objects` entry as an obstacle to draw; null when it lacks what its type needs. */
export function objectObstacle(object) {
  if (!object || !isVector(object.position, 3)) return null;
  const orientation = isVector(object.orientation, 4) ? object.orientation : IDENTITY;
  const { type, size, height, radius } = object;
  if (type === 'box' && isVector(size, 3)) return { type, size, position: object.position, orientation };
  if (type === 'cylinder' && Number.isFinite(height) && Number.isFinite(radius)) {
    return { type, height, radius, position: object.position, orientation };
  }
  if (type === 'sphere' && Number.isFinite(radius)) return { type, radius, position: object.position, orientation };
  return null;
}

const PRIMITIVE_TYPES = { 1: 'box', 2: 'sphere', 3: 'cylinder', BOX: 'box', SPHERE: 'sphere', CYLINDER: 'cylinder' };

/** A MoveIt collision object's primitives, each at the object's pose ∘ its own pose. */
function moveitObstacles(message) {
  if (!message || !Array.isArray(message.primitives)) return [];
  const objectPose = poseOf(message.pose);
  const poses = Array.isArray(message.primitive_poses) ? message.primitive_poses : [];
  return message.primitives.flatMap((primitive, k) => {
    const type = PRIMITIVE_TYPES[String(primitive?.type).toUpperCase()];
    const d = primitive?.dimensions;
    if (!type || !Array.isArray(d) || !d.every(Number.isFinite)) return [];
    const [position, orientation] = compose(objectPose, poseOf(poses[k]));
    if (type === 'box' && d.length === 3) return [{ type, size: d, position, orientation }];
    if (type === 'sphere' && d.length === 1) return [{ type, radius: d[0], position, orientation }];
    if (type === 'cylinder' && d.length === 2) return [{ type, height: d[0], radius: d[1], position, orientation }];
    return [];
  });
}

function poseOf(pose) {
  const p = pose?.position ?? {};
  const q = pose?.orientation;
  const position = [p.x ?? 0, p.y ?? 0, p.z ?? 0];
  const raw = q ? [q.x ?? 0, q.y ?? 0, q.z ?? 0, q.w ?? 0] : IDENTITY;
  const norm = Math.hypot(...raw);
  // All zero is the identity, as MoveIt reads it.
  return [position, norm === 0 ? IDENTITY : raw.map((c) => c / norm)];
}

/** The pose a ∘ b of two [position, [x, y, z, w]] poses. */
export function compose([pa, qa], [pb, qb]) {
  const rotated = rotate(qa, pb);
  return [[pa[0] + rotated[0], pa[1] + rotated[1], pa[2] + rotated[2]], multiply(qa, qb)];
}

function multiply([x1, y1, z1, w1], [x2, y2, z2, w2]) {
  return [
    w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
    w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
    w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
  ];
}

function rotate(q, [x, y, z]) {
  const [qx, qy, qz, qw] = multiply(multiply(q, [x, y, z, 0]), [-q[0], -q[1], -q[2], q[3]]);
  return [qx, qy, qz, qw].slice(0, 3);
}

function isBox(value) {
  return Array.isArray(value) && value.length === 6 && value.every(Number.isFinite);
}
