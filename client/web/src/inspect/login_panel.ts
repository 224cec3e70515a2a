// The operator token (operator_token.ts), from ?token= or the form; the form again, with the
// reason, when the server refuses the token or does not know the room.

import { param } from "../connection";
import { storeToken, tokenFromAddress } from "../operator_token";
import { $ } from "./panel";

export { forgetToken } from "../operator_token";

export interface Login {
  room: string;
  token: string;
}

export function loginFromAddress(): Login {
  const room = (param("room") ?? "").toUpperCase();
  const token = tokenFromAddress(room ? `?room=${room}` : "");
  return { room, token };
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
    storeToken(token);
    window.history.replaceState(null, "", `?room=${room}`);
    onLogin({ room, token });
  });
}
