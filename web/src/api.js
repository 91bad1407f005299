// The service's HTTP API as the page uses it: one function per endpoint, and refusals
// turned into ProblemError carrying the RFC 9457 document, so the form can show its detail.

/** A refused request: the HTTP status and the problem document the service answered. */
export class ProblemError extends Error {
  constructor(status, problem) {
    super(problem.detail || problem.title || `HTTP ${status}`);
    this.status = status;
    this.problem = problem;
  }
}

async function answer(response) {
  const type = response.headers.get('content-type') || '';
  const body = type.includes('json') ? await response.json() : { detail: await response.text() };
  if (!response.ok) throw new ProblemError(response.status, body);
  return body;
}

async function getJson(path) {
  return answer(await fetch(path, { headers: { accept: 'application/json' } }));
}

export const getMaps = () => getJson('/v1/maps');
export const getMap = (name) => getJson(`/v1/maps/${encodeURIComponent(name)}`);
export const getRobot = () => getJson('/v1/robot');
export const getCoursePairs = () => getJson('/v1/course-pairs');

/** POST /v1/plan: the plan document (any status), or a ProblemError. */
export async function postPlan(request) {
  return answer(await fetch('/v1/plan', {
    method: 'POST',
    headers: { 'content-type': 'application/json', accept: 'application/json' },
    body: JSON.stringify(request),
  }));
}
