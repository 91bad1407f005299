// Boxes to draw for a map typed or uploaded into the form, before the service has seen it.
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

/** The six-number boxes of a JSON array, or none when the text is not such JSON. */
export function boxesFromJson(text) {
  try {
    const value = JSON.parse(text);
    return Array.isArray(value) ? value.filter(isBox) : [];
  } catch {
    return [];
  }
}

function isBox(value) {
  return Array.isArray(value) && value.length === 6 && value.every(Number.isFinite);
}
