// The operator's token, which the server prints at its start: it makes rooms (the lobby) and
// opens the inspector. It comes from ?token= or a form and is kept in the tab's session storage,
// so that the lobby and the inspector pages it links to share it; it is taken out of the address
// bar (and so of screenshots and the browser's history) once read.

import { param } from "./connection";

const TOKEN_KEY = "cdp-operator-token";

export function storedToken(): string {
  return sessionStorage.getItem(TOKEN_KEY) ?? "";
}

export function storeToken(token: string): void {
  sessionStorage.setItem(TOKEN_KEY, token);
}

export function forgetToken(): void {
  sessionStorage.removeItem(TOKEN_KEY);
}

// The token of ?token=, stored, with the address rewritten to `query` (e.g. "?room=ABCDE", or ""
// for none); else the stored one.
export function tokenFromAddress(query: string): string {
  const given = param("token");
  if (given === null) return storedToken();
  storeToken(given);
  window.history.replaceState(null, "", query || location.pathname);
  return given;
}
