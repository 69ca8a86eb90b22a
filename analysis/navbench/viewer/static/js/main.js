// The viewer page: one App that owns the playback clock, the selection and the drawing.
// window.navbenchView is the test hook: it reads back what was drawn and drives the page.

import { View } from "./view.js";
import { drawScene } from "./draw.js";
import { gridImage } from "./colormap.js";
import { Timeline } from "./timeline.js";
import { getJSON, LiveSource, LogSource, Trails } from "./sources.js";
import * as panels from "./panels.js";

const $ = (id) => document.getElementById(id);

class App {
  constructor(run) {
    this.run = run;
    this.live = run.mode === "live";
    this.view = new View($("field"));
    this.timeline = new Timeline($("timeline"), (u) => this.seek(u));
    this.t = run.first_utime || 0;
    this.playing = false;
    this.speed = 1;
    this.selected = null;
    this.selectedTask = null;
    this.follow = false;
    this.trailS = Number($("trail").value);
    this.showDispersion = false;
    this.grid = null;
    this.gridImage = null;
    this.current = null;
    this.drawn = null;
    this.framesDrawn = 0;
    this.waiters = [];
    this.ended = false;
    this.trails = new Trails();
    this.source = this.live ? new LiveSource(this) : new LogSource(this);
    this.bind();
    this.view.resize();
    this.view.fit(run.field);
    panels.problems($("problems"), run.problems || []);
    this.renderTasks();
    $("run-title").textContent = this.live ? "live bus" : `${run.log}  ${run.run.scenario || ""} / ${run.run.strategy || ""}`;
    this.status(this.live ? "live: waiting for the first frame" : `${run.frames} frames`, this.live ? "live" : "ok");
  }

  bind() {
    $("play").onclick = () => this.setPlaying(!this.playing);
    $("step-back").onclick = () => this.step(-1);
    $("step-fwd").onclick = () => this.step(1);
    $("speed").onchange = (e) => { this.speed = Number(e.target.value); };
    $("trail").onchange = (e) => { this.trailS = Math.max(0, Number(e.target.value) || 0); this.refresh(); };
    $("follow").onchange = (e) => this.setFollow(e.target.checked);
    $("dispersion").onchange = (e) => this.setDispersion(e.target.checked);
    $("robot-select").onchange = (e) => this.select(e.target.value || null);
    $("fit").onclick = () => { this.view.fit(this.run.field); this.setFollow(false); this.redraw(); };
    const canvas = $("field");
    canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      const rect = canvas.getBoundingClientRect();
      this.view.zoomAt(e.clientX - rect.left, e.clientY - rect.top, e.deltaY < 0 ? 1.15 : 1 / 1.15);
      this.redraw();
    }, { passive: false });
    let drag = null;
    canvas.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY, moved: false }; });
    canvas.addEventListener("pointermove", (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      if (Math.abs(dx) + Math.abs(dy) > 2) drag.moved = true;
      if (drag.moved && !this.follow) { this.view.pan(dx, dy); drag.x = e.clientX; drag.y = e.clientY; this.redraw(); }
    });
    canvas.addEventListener("pointerup", (e) => { if (drag && !drag.moved) this.pick(e); drag = null; });
    window.addEventListener("resize", () => this.redraw());
    window.addEventListener("keydown", (e) => {
      if (e.target.tagName === "INPUT" || e.target.tagName === "SELECT") return;
      if (e.key === " ") { e.preventDefault(); this.setPlaying(!this.playing); }
      if (e.key === "ArrowRight") this.step(1);
      if (e.key === "ArrowLeft") this.step(-1);
      if (e.key === "f") this.setFollow(!this.follow);
    });
    let last = performance.now();
    const tick = (now) => {
      if (this.playing && !this.live) {
        this.t = Math.min(this.t + (now - last) * 1000 * this.speed, this.run.last_utime);
        this.source.request(this.t);
        if (this.t >= this.run.last_utime) this.setPlaying(false);
      }
      last = now;
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  status(text, state = "ok") { $("status").textContent = text; $("status").dataset.state = state; }
  fail(error) { this.status(String(error.message || error), "error"); }

  setPlaying(on) { this.playing = on && !this.live; $("play").textContent = this.playing ? "⏸" : "▶"; }
  setFollow(on) {
    this.follow = on; $("follow").checked = on;
    if (on) this.view.scale = Math.max(this.view.scale, 160);
    this.redraw();
  }

  seek(utime) {
    if (this.live) return Promise.resolve(this.drawn);
    this.t = Math.min(Math.max(utime, this.run.first_utime), this.run.last_utime);
    return this.waitFor(this.source.request(this.t));
  }

  step(direction) {
    if (!this.current || this.live) return Promise.resolve(this.drawn);
    this.setPlaying(false);
    return this.seek(direction > 0 ? this.current.next_utime : this.current.prev_utime);
  }

  refresh() { return this.live ? Promise.resolve(this.drawn) : this.waitFor(this.source.request(this.t)); }

  select(key) {
    this.selected = key;
    $("robot-select").value = key || "";
    return this.refresh();
  }

  pick(event) {
    if (!this.current) return;
    const rect = $("field").getBoundingClientRect();
    const [x, y] = this.view.toWorld(event.clientX - rect.left, event.clientY - rect.top);
    let best = null, bestD = 0.25;
    for (const r of this.current.robots) {
      const d = Math.hypot(r[2] - x, r[3] - y);
      if (d < bestD) { best = `${r[0]}:${r[1]}`; bestD = d; }
    }
    if (best) this.select(best);
  }

  taskById(id) { return (this.run.tasks || []).find((t) => t.task_id === id) || null; }

  async selectTask(id, jump = true) {
    const task = this.taskById(id);
    if (!task) throw new Error(`no task ${id}`);
    this.selectedTask = id;
    this.selected = `${task.team}:${task.robot_id}`;
    $("robot-select").value = this.selected;
    if (this.showDispersion) await this.loadGrid();
    // a task's Start is drawn with its first plan (the planner answers the coach's
    // Start in a later cycle)
    return jump ? this.seek(task.first_plan_utime ?? task.start_utime) : this.refresh();
  }

  async setDispersion(on) {
    this.showDispersion = on;
    $("dispersion").checked = on;
    if (on) await this.loadGrid(); else { this.grid = null; this.gridImage = null; }
    this.redraw();
    return this.drawn;
  }

  async loadGrid() {
    if (this.selectedTask === null || this.live) { this.grid = null; this.gridImage = null; return; }
    if (this.grid && this.grid.task_id === this.selectedTask) return;
    try {
      const grid = await getJSON(`/api/dispersion?task=${this.selectedTask}`);
      this.grid = grid.width ? grid : null;
      this.gridImage = grid.width ? gridImage(grid) : null;
    } catch (error) { this.fail(error); }
  }

  waitFor(sequence) {
    return new Promise((resolve) => this.waiters.push({ sequence, resolve }));
  }

  show(state, sequence) {
    this.current = state;
    this.redraw();
    this.waiters = this.waiters.filter((w) => (w.sequence <= sequence ? (w.resolve(this.drawn), false) : true));
  }

  showLive(state, sequence) {
    this.run.game_events = (this.run.game_events || []).concat(state.new_game_events);
    this.run.task_events = (this.run.task_events || []).concat(state.new_task_events);
    if (state.new_task_events.length) { panels.liveTasks(this.run.tasks, state.new_task_events); this.renderTasks(); }
    if (this.run.first_utime === undefined) this.run.first_utime = state.utime;
    this.run.last_utime = state.utime;
    this.t = state.utime;
    state.trails = this.trails.add(state, this.trailS);
    state.telemetry = this.selected ? state.telemetries[this.selected] || null : null;
    state.task_id = state.telemetry ? state.telemetry.task_id : null;
    this.status(`live: frame ${state.frame}`, "live");
    this.show(state, sequence);
  }

  renderTasks() {
    $("task-count").textContent = `(${(this.run.tasks || []).length})`;
    panels.taskTable($("task-list"), this.run.tasks || [], (t) => this.selectTask(t.task_id));
  }

  updateRobotList(state) {
    const select = $("robot-select");
    const keys = state.robots.map((r) => `${r[0]}:${r[1]}`);
    if (select.options.length - 1 === keys.length) return;
    select.replaceChildren(new Option("none", ""), ...keys.map((k) => new Option(`${k.startsWith("0:") ? "blue" : "yellow"} ${k.slice(2)}`, k)));
    select.value = this.selected || "";
  }

  redraw() {
    const state = this.current;
    if (!state) return;
    this.updateRobotList(state);
    const robot = this.selected ? state.robots.find((r) => `${r[0]}:${r[1]}` === this.selected) : null;
    if (this.follow && robot) this.view.centre = { x: robot[2], y: robot[3] };
    const task = this.taskById(this.selectedTask ?? state.task_id);
    const grid = this.showDispersion ? this.grid : null;
    this.drawn = drawScene(this.view, this.run, state, {
      selected: this.selected, telemetry: state.telemetry, task, events: this.run.game_events,
      grid, gridImage: grid ? this.gridImage : null,
    });
    this.drawn.task_id = state.task_id;
    this.drawn.follow = this.follow;
    this.timeline.first = this.run.first_utime ?? state.utime;
    this.timeline.last = Math.max(this.run.last_utime ?? state.utime, this.timeline.first + 1);
    this.timeline.draw(this.run, state.utime, this.selectedTask);
    this.framesDrawn += 1;
    const canvas = $("field");
    canvas.dataset.drawnUtime = String(state.utime);
    canvas.dataset.framesDrawn = String(this.framesDrawn);
    const banner = $("banner");
    const game = state.referee ? state.referee.state : "RUNNING";
    banner.hidden = game === "RUNNING";
    banner.textContent = game;
    banner.style.background = game === "HALT" ? "#c62828" : "#ef6c00";
    $("clock").textContent = `t = ${(state.utime / 1e6).toFixed(3)} s  frame ${state.frame}`;
    panels.robotInfo($("robot-info"), state, this.selected, state.telemetry);
    panels.markTasks($("task-list"), state.task_id, this.selectedTask);
  }
}

function hook(app) {
  return {
    mode: app.run.mode,
    run: () => app.run,
    drawn: () => ({ ...app.drawn, timeline: app.timeline.drawn }),
    clock: () => ({ t: app.t, playing: app.playing, speed: app.speed, framesDrawn: app.framesDrawn,
      received: app.source.received ?? null }),
    seek: (utime) => app.seek(utime),
    step: (direction) => app.step(direction),
    select: (key) => app.select(key),
    selectTask: (id) => app.selectTask(id),
    setDispersion: (on) => app.setDispersion(on),
    setFollow: (on) => { app.setFollow(on); return app.drawn; },
    play: (speed = 1) => { app.speed = speed; app.setPlaying(true); },
    pause: () => app.setPlaying(false),
  };
}

async function boot() {
  let run;
  try {
    run = await getJSON("/api/run");
  } catch (error) {
    $("status").textContent = `cannot load the run: ${error.message}`;
    $("status").dataset.state = "error";
    return;
  }
  const app = new App(run);
  window.navbenchView = hook(app);
  const params = new URLSearchParams(location.hash.slice(1));
  let first;
  if (params.has("task")) first = app.selectTask(Number(params.get("task"))).catch((e) => app.fail(e));
  else if (params.has("t")) first = app.seek(Number(params.get("t")) * 1e6);
  else first = app.live ? new Promise((resolve) => app.waiters.push({ sequence: 1, resolve })) : app.seek(app.t);
  window.navbenchView.ready = first;
}

boot();
