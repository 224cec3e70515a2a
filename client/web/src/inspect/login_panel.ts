// The inspector token, from ?token= or the form, kept in the tab's session storage; the form
// again, with the reason, when the server refuses the token or does not know the room.

import { param } from "../connection";
import { $ } from "./panel";

const TOKEN_KEY = "cdp-inspector-token";

export interface Login {
  room: string;
  token: string;
}

// The token is moved from the address to the session storage, to keep it out of the address bar
// (and of screenshots and browser history).
export function loginFromAddress(): Login {
  const room = (param("room") ?? "").toUpperCase();
  const token = param("token") ?? sessionStorage.getItem(TOKEN_KEY) ?? "";
  if (param("token")) {
    sessionStorage.setItem(TOKEN_KEY, token);
    window.history.replaceState(null, "", room ? `?room=${room}` : location.pathname);
  }
  return { room, token };
}

export function forgetToken(): void {
  sessionStorage.removeItem(TOKEN_KEY);
}

export function showPanels(): void {
  $("login").hidden = true;
  $("panels").hidden = false;
}

export function showLogin(room: string, error: string): void {
  $("panels").hidden = true;
  $("login").hidden = false;
  const form = $<HTMLFormElement>("login-form");
  (form.elements.namedItem("room") as HTMLInputElement).value = room;
  $("login-error").textContent = error;
}

// The room goes into the address so that a reload inspects it again.
export function bindLogin(onLogin: (login: Login) => void): void {
  $<HTMLFormElement>("login-form").addEventListener("submit", (ev) => {
    ev.preventDefault();
    const form = new FormData(ev.target as HTMLFormElement);
    const room = String(form.get("room")).trim().toUpperCase();
    const token = String(form.get("token")).trim();
    sessionStorage.setItem(TOKEN_KEY, token);
    window.history.replaceState(null, "", `?room=${room}`);
    onLogin({ room, token });
  });
}
