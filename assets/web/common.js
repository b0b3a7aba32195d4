// Shared by label.html and study.html; the server inlines it where a page says
// /*STYLECOST_COMMON_JS*/ (a separate request would need the access token in its URL).
"use strict";
const params = new URLSearchParams(location.search);
const token = params.get("token");
const $ = (id) => document.getElementById(id);

// An API or video path with the access token, when the page was opened with one.
function api(path) {
  if (!token) return path;
  return path + (path.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(token);
}

// A JSON request; throws the server's error message on a 4xx/5xx.
async function call(method, path, body) {
  const opt = { method, headers: {} };
  if (body !== undefined) {
    opt.headers["Content-Type"] = "application/json";
    opt.body = JSON.stringify(body);
  }
  const r = await fetch(api(path), opt);
  const j = await r.json().catch(() => ({ error: "bad reply (" + r.status + ")" }));
  if (!r.ok) throw new Error(j.error || ("HTTP " + r.status));
  return j;
}
