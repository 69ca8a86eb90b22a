// The side panel: the selected robot's numbers, the task list, the log's problems.

function fmt(value, digits = 3, unit = "") {
  return value === null || value === undefined ? "–" : `${Number(value).toFixed(digits)}${unit}`;
}

export function robotInfo(element, state, selected, telemetry) {
  const rows = [];
  const robot = state && selected ? state.robots.find((r) => `${r[0]}:${r[1]}` === selected) : null;
  if (robot) {
    rows.push(["robot", `${robot[0] === 0 ? "blue" : "yellow"} ${robot[1]}`]);
    rows.push(["truth", `${fmt(robot[2])}, ${fmt(robot[3])} m`]);
    rows.push(["heading", fmt((robot[4] * 180) / Math.PI, 1, "°")]);
    rows.push(["speed", fmt(Math.hypot(robot[5], robot[6]), 2, " m/s")]);
  }
  if (telemetry) {
    rows.push(["task", String(telemetry.task_id)], ["state", telemetry.state]);
    rows.push(["plan", `${telemetry.plan_status}, ${telemetry.plan.length} samples`]);
    rows.push(["strategy", telemetry.strategy]);
    rows.push(["goal", `${fmt(telemetry.goal[0])}, ${fmt(telemetry.goal[1])} m`]);
    rows.push(["to goal", `${fmt(telemetry.distance_to_goal)} m, ${fmt(telemetry.estimated_time_to_goal)} s`]);
    rows.push(["elapsed", fmt(telemetry.elapsed_time, 3, " s")]);
    rows.push(["pos. error", fmt(telemetry.position_error, 3, " m")]);
    rows.push(["planning", `${(telemetry.planning_time_us / 1000).toFixed(2)} ms`]);
    rows.push(["obstacles", String((telemetry.obstacles || []).length)]);
  } else if (robot) {
    rows.push(["task", "none this cycle"]);
  }
  element.replaceChildren(...rows.flatMap(([k, v]) => {
    const dt = document.createElement("dt"); dt.textContent = k;
    const dd = document.createElement("dd"); dd.textContent = v;
    return [dt, dd];
  }));
}

export function taskTable(element, tasks, onPick) {
  const table = document.createElement("table");
  table.innerHTML = "<thead><tr><th>task</th><th>robot</th><th>outcome</th><th>time s</th><th>changes</th><th>disp.</th></tr></thead>";
  const body = document.createElement("tbody");
  for (const t of tasks) {
    const tr = document.createElement("tr");
    tr.className = "task";
    tr.dataset.taskId = String(t.task_id);
    const cells = [t.task_id, `${t.team === 0 ? "B" : "Y"}${t.robot_id}`, t.outcome,
      t.total_time_s === null || t.total_time_s === undefined ? "–" : t.total_time_s.toFixed(2),
      (t.change_utimes || []).length, t.dispersion === null || t.dispersion === undefined ? "–" : t.dispersion.toFixed(2)];
    for (const c of cells) { const td = document.createElement("td"); td.textContent = String(c); tr.append(td); }
    tr.addEventListener("click", () => onPick(t));
    body.append(tr);
  }
  table.append(body);
  element.replaceChildren(table);
}

export function markTasks(element, current, selected) {
  for (const tr of element.querySelectorAll("tr.task")) {
    const id = Number(tr.dataset.taskId);
    tr.classList.toggle("current", id === current);
    tr.classList.toggle("selected", id === selected);
  }
}

export function problems(element, list) {
  element.replaceChildren(...(list.length ? list : ["none"]).map((p) => {
    const li = document.createElement("li"); li.textContent = p; return li;
  }));
}

// The live task list, from the coach's task events as they arrive.
export function liveTasks(tasks, events) {
  for (const e of events) {
    if (!e.measured || e.task_id < 0) continue;
    let t = tasks.find((x) => x.task_id === e.task_id);
    if (e.event === "START") {
      t = { task_id: e.task_id, team: e.team, robot_id: e.robot_id, start_utime: e.utime, end_utime: e.utime,
        first_plan_utime: null, outcome: "open", halt_cut: false, change_utimes: [], targets: [e.target],
        total_time_s: null, dispersion: null };
      tasks.push(t);
    } else if (t && e.event === "TARGET_CHANGE") {
      t.change_utimes.push(e.utime); t.targets.push(e.target);
    } else if (t && t.outcome === "open" && ["FINISH", "TIMEOUT", "HALT_CUT", "CANCEL"].includes(e.event)) {
      t.outcome = e.event.toLowerCase(); t.halt_cut = e.event === "HALT_CUT"; t.end_utime = e.utime;
      t.total_time_s = (e.utime - t.start_utime) / 1e6;
    }
  }
  return tasks;
}
