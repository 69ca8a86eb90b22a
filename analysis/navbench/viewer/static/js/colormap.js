// Viridis, sampled at 9 stops and interpolated linearly: the dispersion overlay's colour
// scale (perceptually uniform, readable in grey).

const STOPS = [
  [68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
  [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37],
];

export function viridis(v) {
  const x = Math.min(Math.max(v, 0), 1) * (STOPS.length - 1);
  const i = Math.min(Math.floor(x), STOPS.length - 2);
  const f = x - i;
  return STOPS[i].map((c, k) => Math.round(c + (STOPS[i + 1][k] - c) * f));
}

// An offscreen canvas of a dispersion grid (values 0-255, row 0 at the bottom), each
// written cell coloured, the others transparent.
export function gridImage(grid) {
  const canvas = document.createElement("canvas");
  canvas.width = grid.width;
  canvas.height = grid.height;
  const ctx = canvas.getContext("2d");
  const image = ctx.createImageData(grid.width, grid.height);
  const bytes = Uint8Array.from(atob(grid.values), (c) => c.charCodeAt(0));
  for (let row = 0; row < grid.height; row++) {
    for (let col = 0; col < grid.width; col++) {
      const v = bytes[row * grid.width + col];
      if (v === 0) continue;
      const [r, g, b] = viridis(v / 255);
      const at = ((grid.height - 1 - row) * grid.width + col) * 4; // image row 0 is the top
      image.data.set([r, g, b, 235], at);
    }
  }
  ctx.putImageData(image, 0, 0);
  return canvas;
}
