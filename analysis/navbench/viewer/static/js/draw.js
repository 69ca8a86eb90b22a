// Draws one state on the field and returns what it drew (the test hook reads it back).

import { drawField } from "./field.js";
import { viridis } from "./colormap.js";

export const TEAM_COLOURS = ["#1e88e5", "#fdd835"];
const STATE_COLOURS = {
  vision: "#ffffff", filtered: "#18ffff", predicted: "#ea80fc", reference: "#ffd180",
};
const EVENT_STYLE = {
  BOT_CRASH_UNIQUE: ["#ff1744", "crash"], BOT_CRASH_DRAWN: ["#ff9100", "crash (drawn)"],
  DEFENSE_AREA_INVASION: ["#d500f9", "invasion"],
  ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA: ["#d500f9", "too close"],
  BOT_TOO_FAST_IN_STOP: ["#ffab00", "too fast in STOP"], HALT_MOTION: ["#ff5252", "moved in HALT"],
};
const EVENT_SHOWN_US = 3e6;

export function eventStyle(type) { return EVENT_STYLE[type] || ["#ffffff", type]; }

function cross(ctx, x, y, r) {
  ctx.beginPath();
  ctx.moveTo(x - r, y - r); ctx.lineTo(x + r, y + r);
  ctx.moveTo(x - r, y + r); ctx.lineTo(x + r, y - r);
  ctx.stroke();
}

function arrow(ctx, x, y, vx, vy, seconds, px) {
  const ex = x + vx * seconds, ey = y + vy * seconds;
  if (Math.hypot(ex - x, ey - y) < 3 * px) return;
  ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(ex, ey); ctx.stroke();
}

function drawTrails(ctx, trails, px) {
  ctx.lineWidth = 1.5 * px;
  for (const [key, points] of Object.entries(trails || {})) {
    if (points.length < 2) continue;
    ctx.strokeStyle = key.startsWith("0:") ? "rgba(100,181,246,0.55)" : "rgba(255,241,118,0.55)";
    ctx.beginPath();
    ctx.moveTo(points[0][0], points[0][1]);
    for (const [x, y] of points) ctx.lineTo(x, y);
    ctx.stroke();
  }
}

function drawRobot(ctx, view, r, radius, selected, px) {
  const [team, id, x, y, theta] = r;
  ctx.fillStyle = TEAM_COLOURS[team] || "#9e9e9e";
  ctx.beginPath(); ctx.arc(x, y, radius, 0, 2 * Math.PI); ctx.fill();
  ctx.strokeStyle = "#111"; ctx.lineWidth = 1 * px;
  ctx.stroke();
  ctx.strokeStyle = "#111"; ctx.lineWidth = 2.5 * px;
  ctx.beginPath(); ctx.moveTo(x, y);
  ctx.lineTo(x + Math.cos(theta) * radius, y + Math.sin(theta) * radius); ctx.stroke();
  if (selected) {
    ctx.strokeStyle = "#ffab40"; ctx.lineWidth = 2.5 * px;
    ctx.beginPath(); ctx.arc(x, y, radius + 4 * px, 0, 2 * Math.PI); ctx.stroke();
  }
  const [sx, sy] = view.toScreen(x, y);
  return { team, id, x, y, theta, px: sx, py: sy };
}

function drawLabels(view, robots) {
  const ctx = view.screenContext();
  ctx.font = "bold 11px system-ui"; ctx.textAlign = "center"; ctx.textBaseline = "middle";
  for (const r of robots) {
    ctx.fillStyle = r.team === 1 ? "#111" : "#fff";
    ctx.fillText(String(r.id), r.px, r.py + Math.max(0, 0.04 * view.scale));
  }
}

function drawObstacles(ctx, obstacles, px) {
  ctx.strokeStyle = "#ff5252"; ctx.lineWidth = 1.5 * px;
  for (const o of obstacles) {
    ctx.setLineDash(o.kind === 2 ? [3 * px, 3 * px] : o.kind === 1 ? [8 * px, 3 * px] : []);
    ctx.beginPath();
    if (o.kind === 3) {
      const r = o.radius || 0;
      ctx.roundRect(o.x - r, o.y - r, o.max_x - o.x + 2 * r, o.max_y - o.y + 2 * r, r);
    } else {
      ctx.arc(o.x, o.y, Math.max(o.radius, px), 0, 2 * Math.PI);
    }
    ctx.stroke();
    if (o.kind === 1) arrow(ctx, o.x, o.y, o.vx, o.vy, 0.5, px);
  }
  ctx.setLineDash([]);
}

function drawPlan(ctx, tel, task, px) {
  const plan = tel.plan;
  if (task && task.targets && task.targets.length > 1) {
    ctx.strokeStyle = "rgba(255,64,129,0.5)"; ctx.lineWidth = 1 * px;
    ctx.setLineDash([4 * px, 4 * px]);
    ctx.beginPath();
    task.targets.forEach(([x, y], k) => (k ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    ctx.stroke(); ctx.setLineDash([]);
    for (const [x, y] of task.targets.slice(0, -1)) cross(ctx, x, y, 4 * px);
  }
  if (plan.length > 1) {
    ctx.strokeStyle = "#ff9100"; ctx.lineWidth = 3 * px;
    ctx.beginPath(); ctx.moveTo(plan[0][1], plan[0][2]);
    for (const s of plan) ctx.lineTo(s[1], s[2]);
    ctx.stroke();
    ctx.fillStyle = "#ff9100";
    for (const s of plan) { ctx.beginPath(); ctx.arc(s[1], s[2], 2 * px, 0, 2 * Math.PI); ctx.fill(); }
  }
  ctx.strokeStyle = "#ff4081"; ctx.lineWidth = 3 * px;
  if (tel.goal[0] !== null) cross(ctx, tel.goal[0], tel.goal[1], 7 * px);
  for (const [name, colour] of Object.entries(STATE_COLOURS)) {
    const s = tel.states[name];
    if (!s || s[0] === null) continue;
    ctx.strokeStyle = colour; ctx.lineWidth = 2 * px;
    ctx.beginPath(); ctx.arc(s[0], s[1], 5 * px, 0, 2 * Math.PI); ctx.stroke();
    arrow(ctx, s[0], s[1], s[2], s[3], 0.3, px);
  }
}

function drawEvents(ctx, events, utime, px) {
  const drawn = [];
  for (const e of events || []) {
    if (e.x === null || utime - e.utime > EVENT_SHOWN_US || e.utime > utime) continue;
    const [colour] = eventStyle(e.type);
    const fade = 1 - (utime - e.utime) / EVENT_SHOWN_US;
    ctx.globalAlpha = 0.35 + 0.65 * fade;
    ctx.strokeStyle = colour; ctx.lineWidth = 3 * px;
    cross(ctx, e.x, e.y, 9 * px);
    ctx.beginPath(); ctx.arc(e.x, e.y, 16 * px, 0, 2 * Math.PI); ctx.stroke();
    ctx.globalAlpha = 1;
    drawn.push({ type: e.type, utime: e.utime, x: e.x, y: e.y });
  }
  return drawn;
}

function drawScaleBar(view) {
  const ctx = view.screenContext();
  const metres = [0.1, 0.2, 0.5, 1, 2, 5].find((m) => m * view.scale >= 60) || 5;
  const x = 14, y = view.height - 16, w = metres * view.scale;
  ctx.fillStyle = "rgba(0,0,0,0.55)"; ctx.fillRect(x - 6, y - 18, w + 12, 26);
  ctx.strokeStyle = "#fff"; ctx.lineWidth = 2;
  ctx.beginPath(); ctx.moveTo(x, y - 4); ctx.lineTo(x, y); ctx.lineTo(x + w, y); ctx.lineTo(x + w, y - 4);
  ctx.stroke();
  ctx.fillStyle = "#fff"; ctx.font = "11px system-ui"; ctx.textAlign = "center";
  ctx.fillText(metres >= 1 ? `${metres} m` : `${metres * 100} cm`, x + w / 2, y - 6);
}

export function drawColourBar(view, grid) {
  const ctx = view.screenContext();
  const h = Math.min(180, view.height * 0.4), w = 14;
  const x = view.width - 64, y = 40;
  ctx.fillStyle = "rgba(0,0,0,0.6)"; ctx.fillRect(x - 8, y - 30, 70, h + 52);
  for (let k = 0; k < h; k++) {
    const [r, g, b] = viridis(1 - k / h);
    ctx.fillStyle = `rgb(${r},${g},${b})`; ctx.fillRect(x, y + k, w, 1);
  }
  ctx.fillStyle = "#fff"; ctx.font = "11px system-ui"; ctx.textAlign = "left";
  for (const v of [0, 0.25, 0.5, 0.75, 1]) ctx.fillText(v.toFixed(2), x + w + 4, y + (1 - v) * h + 4);
  ctx.fillText("cell α", x - 2, y - 16);
  ctx.fillText(`score ${grid.score === null ? "–" : grid.score.toFixed(2)}`, x - 2, y + h + 16);
}

export function drawScene(view, run, state, options) {
  view.resize();
  const px = 1 / view.scale;
  const ctx = view.worldContext();
  ctx.clearRect(-1e3, -1e3, 2e3, 2e3);
  drawField(ctx, run.field, px);
  const drawn = { utime: state.utime, frame: state.frame, robots: [], markers: [], plan: null,
    obstacles: 0, dispersion: null, selected: options.selected, scale: view.scale,
    centre: { ...view.centre } };
  if (options.grid && options.gridImage) {
    const g = options.grid;
    ctx.save(); ctx.imageSmoothingEnabled = false;
    ctx.translate(g.x0, g.y0 + g.height * g.cell_m); ctx.scale(1, -1);
    ctx.drawImage(options.gridImage, 0, 0, g.width * g.cell_m, g.height * g.cell_m);
    ctx.restore();
    drawn.dispersion = { task_id: g.task_id, cells: g.cells, score: g.score };
  }
  drawTrails(ctx, state.trails, px);
  const tel = options.telemetry;
  if (tel) {
    drawObstacles(ctx, tel.obstacles || [], px);
    drawPlan(ctx, tel, options.task, px);
    drawn.plan = { row: tel.row, utime: tel.utime, task_id: tel.task_id, state: tel.state,
      samples: tel.plan.length, first: tel.plan.length ? [tel.plan[0][1], tel.plan[0][2]] : null,
      last: tel.plan.length ? [tel.plan.at(-1)[1], tel.plan.at(-1)[2]] : null };
    drawn.obstacles = (tel.obstacles || []).length;
  }
  for (const r of state.robots) {
    drawn.robots.push(drawRobot(ctx, view, r, run.robot_radius_m, options.selected === `${r[0]}:${r[1]}`, px));
  }
  if (state.ball) {
    ctx.fillStyle = "#ff6d00";
    ctx.beginPath(); ctx.arc(state.ball[0], state.ball[1], Math.max(0.0215, 3 * px), 0, 2 * Math.PI); ctx.fill();
    drawn.ball = state.ball;
  }
  drawn.markers = drawEvents(ctx, options.events, state.utime, px);
  drawLabels(view, drawn.robots);
  drawScaleBar(view);
  if (drawn.dispersion) drawColourBar(view, options.grid);
  return drawn;
}
