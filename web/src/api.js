// The service's HTTP API as the page uses it: one function per endpoint, and refusals
// turned into ProblemError carrying the RFC 9457 document, so the form can show its detail.
// A service with tokens gets the one the user gave (kept in this tab's sessionStorage, so it
// is gone when the tab closes) as `Authorization: Bearer`.

const TOKEN_KEY = 'panda-planner-token';

/** The access token the user gave in this tab, or ''. */
export const storedToken = () => sessionStorage.getItem(TOKEN_KEY) || '';

/** Keeps `token` for this tab's requests; an empty one forgets it. */
export function storeToken(token) {
  if (token) sessionStorage.setItem(TOKEN_KEY, token);
  else sessionStorage.removeItem(TOKEN_KEY);
}

function withToken(headers) {
  const token = storedToken();
  return token ? { ...headers, authorization: `Bearer ${token}` } : headers;
}

import { readEvents } from './sse.js';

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
  return answer(await fetch(path, { headers: withToken({ accept: 'application/json' }) }));
}

export const getMaps = () => getJson('/v1/maps');
export const getMap = (name) => getJson(`/v1/maps/${encodeURIComponent(name)}`);
export const getRobot = () => getJson('/v1/robot');
export const getCoursePairs = () => getJson('/v1/course-pairs');

/** POST /v1/plan: the plan document (any status), or a ProblemError. */
export async function postPlan(request) {
  return answer(await fetch('/v1/plan', {
    method: 'POST',
    headers: withToken({ 'content-type': 'application/json', accept: 'application/json' }),
    body: JSON.stringify(request),
  }));
}

/**
 * POST /v1/experiments: the experiment's events as they come, `{event, data}` with `data`
 * parsed, or a ProblemError when the document is refused. `signal` aborts the fetch, and
 * the service stops the experiment when the connection closes.
 */
export async function* postExperiment(document, signal) {
  const response = await fetch('/v1/experiments', {
    method: 'POST',
    headers: { 'content-type': 'application/json', accept: 'text/event-stream' },
    body: typeof document === 'string' ? document : JSON.stringify(document),
    signal,
  });
  if (!response.ok || !(response.headers.get('content-type') || '').startsWith('text/event-stream')) {
    await answer(response);
    throw new ProblemError(response.status, { title: 'Not an event stream', detail: `the service answered ${response.headers.get('content-type')}` });
  }
  for await (const { event, data } of readEvents(response.body)) {
    yield { event, data: JSON.parse(data) };
  }
}
