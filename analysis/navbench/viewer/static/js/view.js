// The field-to-screen transform: metres (x right, y up) to canvas pixels (y down).

export class View {
  constructor(canvas) {
    this.canvas = canvas;
    this.scale = 50; // px per m
    this.centre = { x: 0, y: 0 };
    this.ratio = 1;
  }

  // Matches the canvas's backing store to its CSS size (sharp lines on HiDPI screens).
  resize() {
    const rect = this.canvas.getBoundingClientRect();
    this.ratio = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(rect.width * this.ratio));
    const h = Math.max(1, Math.round(rect.height * this.ratio));
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
    }
  }

  get width() { return this.canvas.width / this.ratio; }
  get height() { return this.canvas.height / this.ratio; }

  fit(field) {
    const halfL = field.length / 2 + field.boundary + field.goal_depth;
    const halfW = field.width / 2 + field.boundary;
    this.scale = Math.min(this.width / (2 * halfL), this.height / (2 * halfW)) * 0.97;
    this.centre = { x: 0, y: 0 };
  }

  toScreen(x, y) {
    return [
      this.width / 2 + (x - this.centre.x) * this.scale,
      this.height / 2 - (y - this.centre.y) * this.scale,
    ];
  }

  toWorld(px, py) {
    return [
      this.centre.x + (px - this.width / 2) / this.scale,
      this.centre.y - (py - this.height / 2) / this.scale,
    ];
  }

  // The context with the world transform applied: draw in metres; 1 / scale is one pixel.
  worldContext() {
    const ctx = this.canvas.getContext("2d");
    ctx.setTransform(this.ratio, 0, 0, this.ratio, 0, 0);
    ctx.translate(this.width / 2, this.height / 2);
    ctx.scale(this.scale, -this.scale);
    ctx.translate(-this.centre.x, -this.centre.y);
    return ctx;
  }

  screenContext() {
    const ctx = this.canvas.getContext("2d");
    ctx.setTransform(this.ratio, 0, 0, this.ratio, 0, 0);
    return ctx;
  }

  zoomAt(px, py, factor) {
    const [wx, wy] = this.toWorld(px, py);
    this.scale = Math.min(Math.max(this.scale * factor, 5), 5000);
    const [nx, ny] = this.toWorld(px, py);
    this.centre.x += wx - nx;
    this.centre.y += wy - ny;
  }

  pan(dxPx, dyPx) {
    this.centre.x -= dxPx / this.scale;
    this.centre.y += dyPx / this.scale;
  }
}
