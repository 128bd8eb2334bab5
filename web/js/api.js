// JSON API client: every call carries the access token (Authorization:
// Bearer). The token comes from the sign-in form or, once, from the page URL
// (?token=...), and is kept in sessionStorage only (it dies with the tab).

const TOKEN_KEY = 'touchline.token';
const ANALYST_KEY = 'touchline.analyst';

export class ApiError extends Error {
  constructor(status, message, body = null) {
    super(message);
    this.status = status;
    this.body = body;  // The JSON answer (a 409 carries the current tag).
  }
}

export function takeTokenFromUrl() {
  const url = new URL(window.location.href);
  const token = url.searchParams.get('token');
  if (token) {
    sessionStorage.setItem(TOKEN_KEY, token);
    url.searchParams.delete('token');
    // Keep the token out of the history and out of anything copied from the address bar.
    window.history.replaceState(null, '', url.pathname + url.search + url.hash);
  }
}

export const session = {
  get token() { return sessionStorage.getItem(TOKEN_KEY) || ''; },
  set token(value) { sessionStorage.setItem(TOKEN_KEY, value); },
  get analyst() { return sessionStorage.getItem(ANALYST_KEY) || ''; },
  set analyst(value) { sessionStorage.setItem(ANALYST_KEY, value); },
  clear() { sessionStorage.removeItem(TOKEN_KEY); sessionStorage.removeItem(ANALYST_KEY); },
};

async function request(method, path, { body, query, raw } = {}) {
  const url = new URL(path, window.location.origin);
  for (const [k, v] of Object.entries(query || {})) {
    if (v !== undefined && v !== null && v !== '') url.searchParams.set(k, v);
  }
  const headers = { Authorization: `Bearer ${session.token}` };
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  const res = await fetch(url, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  if (!res.ok) {
    let message = `HTTP ${res.status}`;
    let json = null;
    try { json = await res.json(); message = json.error || message; } catch { /* not JSON */ }
    throw new ApiError(res.status, message, json);
  }
  if (raw) return res;
  return res.json();
}

export const api = {
  status: () => request('GET', '/api/status'),
  signIn: (name) => request('POST', '/api/analysts', { body: { analyst: name } }),
  analysts: () => request('GET', '/api/analysts'),
  matches: () => request('GET', '/api/matches'),
  schema: (matchId) => request('GET', `/api/matches/${matchId}/schema`),
  tags: (matchId) => request('GET', `/api/matches/${matchId}/tags`),
  changes: (matchId, since) => request('GET', `/api/matches/${matchId}/changes`, { query: { since } }),
  addTag: (matchId, tag) => request('POST', `/api/matches/${matchId}/tags`, { body: tag }),
  // RFC 7396 merge patch of some fields; `revision` makes a stale edit a 409.
  patchTag: (id, patch) => request('PATCH', `/api/tags/${id}`, { body: patch }),
  deleteTag: (id, analyst) => request('DELETE', `/api/tags/${id}`, { query: { analyst } }),
  history: (id) => request('GET', `/api/tags/${id}/history`),
  agreement: (matchId, query) => request('GET', `/api/matches/${matchId}/agreement`, { query }),
  query: (matchId, where) => request('GET', `/api/matches/${matchId}/query`, { query: { where } }),
  exportFile: (matchId, format, where) =>
    request('GET', `/api/matches/${matchId}/export`, { query: { format, where }, raw: true }),
  analysis: (matchId) => request('GET', `/api/matches/${matchId}/analysis`),
  tracks: (matchId, fromMs, toMs) =>
    request('GET', `/api/matches/${matchId}/tracks`, { query: { from_ms: fromMs, to_ms: toMs } }),
  pose: (matchId, fromMs, toMs) =>
    request('GET', `/api/matches/${matchId}/pose`, { query: { from_ms: fromMs, to_ms: toMs } }),
};

// Media URLs carry the token as a query parameter: a <video src> cannot send headers.
export function mediaUrl(path) {
  return `${path}${path.includes('?') ? '&' : '?'}token=${encodeURIComponent(session.token)}`;
}
