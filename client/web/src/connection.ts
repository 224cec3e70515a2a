// One WebSocket to cdp-server's /ws: the hello, the dispatch of the server's messages by type,
// and a keep-alive ping. The hider's resume token is kept in sessionStorage so that a reload or
// a dropped connection rejoins the same game at the same step (docs/protocol.md, "resume").

import { PROTOCOL_VERSION } from "./protocol";
import type { ClientMessage, Hello, Role, ServerMessage } from "./protocol";

export type Handler = (msg: ServerMessage) => void;

export interface ConnectionOptions {
  role: Role;
  room: string;
  token?: string;
  onMessage: Handler;
  onClose?: (reason: string) => void;
}

function socketUrl(): string {
  const scheme = location.protocol === "https:" ? "wss:" : "ws:";
  return `${scheme}//${location.host}/ws`;
}

const resumeKey = (room: string) => `cdp-resume-${room}`;

export class Connection {
  private ws: WebSocket | null = null;
  private pingTimer: number | undefined;
  private closedByUs = false;
  private ended = false;
  private retries = 0;

  constructor(private readonly opts: ConnectionOptions) {}

  open(): void {
    this.closedByUs = false;
    const ws = new WebSocket(socketUrl());
    this.ws = ws;
    ws.onopen = () => {
      this.retries = 0;
      const hello: Hello = { type: "hello", version: PROTOCOL_VERSION, role: this.opts.role, room: this.opts.room };
      if (this.opts.token) hello.token = this.opts.token;
      if (this.opts.role === "hider") {
        const resume = sessionStorage.getItem(resumeKey(this.opts.room));
        if (resume) hello.resume = resume;
      }
      ws.send(JSON.stringify(hello));
      // Well inside the server's idle timeout; also shows a dead connection early.
      this.pingTimer = window.setInterval(() => this.send({ type: "ping" }), 20000);
    };
    ws.onmessage = (ev: MessageEvent) => {
      let msg: ServerMessage;
      try {
        msg = JSON.parse(String(ev.data)) as ServerMessage;
      } catch {
        return; // the server only sends JSON; nothing sensible to do with anything else
      }
      if (msg.type === "welcome" && msg.resume_token)
        sessionStorage.setItem(resumeKey(this.opts.room), msg.resume_token);
      if (msg.type === "end") {
        this.ended = true;
        sessionStorage.removeItem(resumeKey(this.opts.room));
      }
      // A stale resume token (the server restarted, or the token expired): join afresh.
      if (msg.type === "error" && msg.code === "bad_resume") {
        sessionStorage.removeItem(resumeKey(this.opts.room));
        this.ws?.close();
        return;
      }
      this.opts.onMessage(msg);
    };
    ws.onclose = (ev: CloseEvent) => {
      window.clearInterval(this.pingTimer);
      if (this.closedByUs || this.ended) return;
      // Refusals that closing the socket means (bad version, bad token) are final; a dropped
      // network is retried a few times, the hider with its resume token.
      const final = ev.code === 1008;
      if (!final && this.retries < 5) {
        this.retries += 1;
        this.opts.onClose?.(`connection lost, reconnecting (${this.retries}/5)`);
        window.setTimeout(() => this.open(), 500 * this.retries);
        return;
      }
      this.opts.onClose?.(ev.reason || `connection closed (${ev.code})`);
    };
  }

  send(msg: ClientMessage): void {
    if (this.ws && this.ws.readyState === WebSocket.OPEN) this.ws.send(JSON.stringify(msg));
  }

  close(): void {
    this.closedByUs = true;
    this.ws?.close();
  }
}

// The query string of the page: ?room=CODE&token=T
export function param(name: string): string | null {
  return new URLSearchParams(location.search).get(name);
}
