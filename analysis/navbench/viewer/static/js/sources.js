// Where states come from: a recorded run (one HTTP request at a time, always for the
// newest wanted instant, so playing fast skips frames instead of queueing requests) or a
// live bus (a WebSocket that gets one state per "ready", always the newest).

export async function getJSON(url) {
  const response = await fetch(url, { cache: "no-store" });
  const body = await response.json().catch(() => ({ error: `${response.status} ${response.statusText}` }));
  if (!response.ok) throw new Error(body.error || `${url}: ${response.status}`);
  return body;
}

export class LogSource {
  constructor(app) {
    this.app = app;
    this.inflight = false;
    this.wanted = null;
    this.sequence = 0; // of the last request made
  }

  request(utime) {
    const sequence = ++this.sequence;
    this.wanted = { utime, sequence };
    this.pump();
    return sequence;
  }

  async pump() {
    if (this.inflight || this.wanted === null) return;
    const { utime, sequence } = this.wanted;
    this.wanted = null;
    this.inflight = true;
    const app = this.app;
    const query = new URLSearchParams({ t: String(Math.round(utime)), trail: String(app.trailS) });
    if (app.selected) query.set("robot", app.selected);
    try {
      const state = await getJSON(`/api/state?${query}`);
      app.show(state, sequence);
    } catch (error) {
      app.fail(error);
    } finally {
      this.inflight = false;
      this.pump();
    }
  }
}

export class LiveSource {
  constructor(app) {
    this.app = app;
    this.sequence = 0;
    this.received = 0;
    this.latest = null; // a state received, not drawn yet
    this.owed = false; // a "ready" held back until it is drawn
    const scheme = location.protocol === "https:" ? "wss" : "ws";
    this.socket = new WebSocket(`${scheme}://${location.host}/api/live`);
    this.socket.addEventListener("open", () => this.ready());
    this.socket.addEventListener("message", (event) => this.message(JSON.parse(event.data)));
    this.socket.addEventListener("close", () => app.status(app.ended ? "run ended" : "disconnected", "error"));
  }

  ready() {
    if (this.socket.readyState === WebSocket.OPEN) this.socket.send(JSON.stringify({ type: "ready" }));
  }

  message(message) {
    if (message.type === "ended") {
      this.app.ended = true;
      this.app.status(`run ended; see it again: ${message.view_command}`, "live");
      return;
    }
    this.received += 1;
    // At most one state waits to be drawn and one is on its way: the next is asked for at
    // once unless a state is still waiting, else once that one is on screen. A slow page
    // gets fewer frames (the server always sends the newest), never older ones.
    const waiting = this.latest !== null;
    this.latest = message;
    if (waiting) { this.owed = true; return; }
    requestAnimationFrame(() => this.draw());
    this.ready();
  }

  draw() {
    const message = this.latest;
    this.latest = null;
    this.app.showLive(message, ++this.sequence);
    if (this.owed) { this.owed = false; this.ready(); }
  }

  request() { return this.sequence; }
}

// Live trails: each robot's positions over the last seconds, kept in the page.
export class Trails {
  constructor() { this.points = new Map(); }

  add(state, seconds) {
    const horizon = state.utime - seconds * 1e6;
    for (const [team, id, x, y] of state.robots) {
      const key = `${team}:${id}`;
      const list = this.points.get(key) || [];
      list.push([state.utime, x, y]);
      while (list.length && list[0][0] < horizon) list.shift();
      this.points.set(key, list);
    }
    const out = {};
    for (const [key, list] of this.points) out[key] = list.map(([, x, y]) => [x, y]);
    return out;
  }
}
