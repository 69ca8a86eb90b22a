// The run's timeline: the game state (HALT / STOP shading), each task's bar with its
// Start, Change Target, Finish and HALT marks, the fouls, and the playhead. Click or drag
// to scrub.

import { eventStyle } from "./draw.js";

const OUTCOME_COLOURS = { finish: "#42a5f5", timeout: "#9e9e9e", halt_cut: "#ff1744", cancel: "#757575", open: "#bdbdbd" };

export class Timeline {
  constructor(canvas, onSeek) {
    this.canvas = canvas;
    this.onSeek = onSeek;
    this.first = 0;
    this.last = 1;
    this.drawn = [];
    let dragging = false;
    const seek = (event) => {
      const rect = canvas.getBoundingClientRect();
      const f = Math.min(Math.max((event.clientX - rect.left) / rect.width, 0), 1);
      this.onSeek(this.first + f * (this.last - this.first));
    };
    canvas.addEventListener("pointerdown", (e) => { dragging = true; canvas.setPointerCapture(e.pointerId); seek(e); });
    canvas.addEventListener("pointermove", (e) => { if (dragging) seek(e); });
    canvas.addEventListener("pointerup", () => { dragging = false; });
  }

  x(utime, width) { return ((utime - this.first) / Math.max(1, this.last - this.first)) * width; }

  draw(run, utime, selectedTask) {
    const ratio = window.devicePixelRatio || 1;
    const rect = this.canvas.getBoundingClientRect();
    this.canvas.width = Math.max(1, Math.round(rect.width * ratio));
    this.canvas.height = Math.max(1, Math.round(rect.height * ratio));
    const ctx = this.canvas.getContext("2d");
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    const w = rect.width, h = rect.height;
    ctx.clearRect(0, 0, w, h);
    const marks = [];
    this.shadeGameStates(ctx, run.referee || [], w, h);
    this.drawTasks(ctx, run.tasks || [], w, selectedTask, marks);
    this.drawFouls(ctx, run.game_events || [], w, h, marks);
    this.drawAxis(ctx, w, h);
    const x = this.x(utime, w);
    ctx.strokeStyle = "#fff"; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(x, 0); ctx.lineTo(x, h); ctx.stroke();
    this.drawn = marks;
  }

  shadeGameStates(ctx, changes, w, h) {
    changes.forEach((c, k) => {
      if (c.state === "RUNNING") return;
      const end = k + 1 < changes.length ? changes[k + 1].utime : this.last;
      ctx.fillStyle = c.state === "HALT" ? "rgba(198,40,40,0.45)" : "rgba(255,145,0,0.35)";
      const x0 = this.x(c.utime, w);
      ctx.fillRect(x0, 0, Math.max(1, this.x(end, w) - x0), h - 14);
      ctx.fillStyle = "#fff"; ctx.font = "10px system-ui"; ctx.fillText(c.state, x0 + 2, 10);
    });
  }

  drawTasks(ctx, tasks, w, selectedTask, marks) {
    const robots = [...new Set(tasks.map((t) => `${t.team}:${t.robot_id}`))];
    const lane = Math.max(6, Math.min(16, 44 / Math.max(1, robots.length)));
    for (const t of tasks) {
      const y = 16 + robots.indexOf(`${t.team}:${t.robot_id}`) * lane;
      const x0 = this.x(t.start_utime, w), x1 = this.x(t.end_utime, w);
      ctx.fillStyle = t.task_id === selectedTask ? "rgba(255,171,64,0.8)" : "rgba(144,164,174,0.45)";
      ctx.fillRect(x0, y, Math.max(1, x1 - x0), lane - 2);
      ctx.fillStyle = "#69f0ae"; ctx.fillRect(x0, y - 1, 2, lane);
      marks.push({ kind: "start", utime: t.start_utime, task_id: t.task_id });
      ctx.fillStyle = "#ffab40";
      for (const u of t.change_utimes) {
        ctx.fillRect(this.x(u, w), y + 1, 1.5, lane - 4);
        marks.push({ kind: "change_target", utime: u, task_id: t.task_id });
      }
      ctx.fillStyle = OUTCOME_COLOURS[t.outcome] || "#fff";
      ctx.fillRect(x1 - 2, y - 1, 3, lane);
      marks.push({ kind: t.halt_cut ? "halt" : t.outcome, utime: t.end_utime, task_id: t.task_id });
    }
  }

  drawFouls(ctx, events, w, h, marks) {
    const y = h - 24;
    for (const e of events) {
      const [colour] = eventStyle(e.type);
      const x = this.x(e.utime, w);
      ctx.strokeStyle = colour; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(x - 4, y - 4); ctx.lineTo(x + 4, y + 4);
      ctx.moveTo(x - 4, y + 4); ctx.lineTo(x + 4, y - 4); ctx.stroke();
      marks.push({ kind: e.type, utime: e.utime });
    }
  }

  drawAxis(ctx, w, h) {
    const span = (this.last - this.first) / 1e6;
    const step = [0.5, 1, 2, 5, 10, 20, 30, 60, 120, 300].find((s) => (s / Math.max(span, 1e-6)) * w >= 70) || 600;
    ctx.fillStyle = "#9e9e9e"; ctx.font = "10px system-ui"; ctx.textAlign = "center";
    const t0 = this.first / 1e6;
    for (let t = Math.ceil(t0 / step) * step; t <= this.last / 1e6; t += step) {
      const x = this.x(t * 1e6, w);
      ctx.fillRect(x, h - 14, 1, 4);
      ctx.fillText(`${t.toFixed(step < 1 ? 1 : 0)} s`, x, h - 2);
    }
    ctx.textAlign = "left";
  }
}
