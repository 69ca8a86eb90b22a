// The field to scale for its division: carpet, boundary, lines, centre circle, defense
// areas and goals (blue defends negative x), in metres on a world context.

export function drawField(ctx, f, px) {
  const halfL = f.length / 2;
  const halfW = f.width / 2;
  const b = f.boundary;
  ctx.fillStyle = "#2e7d32";
  ctx.fillRect(-halfL - b - f.goal_depth, -halfW - b, f.length + 2 * (b + f.goal_depth), f.width + 2 * b);
  ctx.strokeStyle = "rgba(255,255,255,0.9)";
  ctx.lineWidth = 1.5 * px;
  ctx.strokeRect(-halfL, -halfW, f.length, f.width);
  ctx.beginPath();
  ctx.moveTo(0, -halfW);
  ctx.lineTo(0, halfW);
  ctx.moveTo(-halfL, 0);
  ctx.lineTo(halfL, 0);
  ctx.stroke();
  ctx.beginPath();
  ctx.arc(0, 0, f.circle, 0, 2 * Math.PI);
  ctx.stroke();
  for (const [sign, colour] of [[-1, "#42a5f5"], [1, "#ffee58"]]) {
    const line = sign * halfL;
    const inner = line - sign * f.defense_depth;
    ctx.strokeStyle = "rgba(255,255,255,0.9)";
    ctx.lineWidth = 1.5 * px;
    ctx.strokeRect(Math.min(line, inner), -f.defense_width / 2, f.defense_depth, f.defense_width);
    ctx.strokeStyle = colour;
    ctx.lineWidth = 3 * px;
    const back = line + sign * f.goal_depth;
    ctx.beginPath();
    ctx.moveTo(line, -f.goal_width / 2);
    ctx.lineTo(back, -f.goal_width / 2);
    ctx.lineTo(back, f.goal_width / 2);
    ctx.lineTo(line, f.goal_width / 2);
    ctx.stroke();
  }
}
