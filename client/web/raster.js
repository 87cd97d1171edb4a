// The layer under the curves: the picture and the points, on a <canvas>. One SVG element per
// point costs the browser a layout object each, and at 50,000 points every edit rebuilt them all;
// here the dots are stamped into the canvas's pixels (a few milliseconds for 50,000), and a drag
// repaints only the dragged one over a copy of the others.

import { displayPositions, toFrame } from './frame.js';

const INK = '#111827';
const DENSE_INK = '#6b7280';
const RGB = { [INK]: [0x11, 0x18, 0x27], [DENSE_INK]: [0x6b, 0x72, 0x80] };
// Dot radii in CSS pixels: the usual dot, smaller from this many points, and the level of detail
// where points would be closer on the screen than DENSE_SPACING_PX: small grey squares, so that
// they do not form a band that hides the curve drawn over them.
const RADIUS_PX = 4;
const MANY_POINTS = 2000;
const DENSE_SPACING_PX = 6;
const DENSE_SIZE_PX = 1.5;
const PACKED = 1.5;
// Small pictures blown up past this many screen pixels per picture pixel show their pixels,
// which is what was sampled.
const PIXELATED_FROM = 3;

/** The screen positions (CSS px) of `points` as [x0, y0, x1, y1, ...], no array per point. */
function screenPositions(points, { frame, view }) {
  const xy = displayPositions(points, frame);
  for (let i = 0; i < xy.length; i += 2) {
    xy[i] = xy[i] * view.k + view.ox;
    xy[i + 1] = xy[i + 1] * view.k + view.oy;
  }
  return xy;
}

/**
 * Whether the points on the screen are packed tighter than DENSE_SPACING_PX: more than PACKED of
 * them per square of that size, on average over the squares that hold any. Along a curve, as over
 * an area, that is what makes the dots merge into a band.
 */
function packed(xy, width, height) {
  const columns = Math.ceil(width / DENSE_SPACING_PX);
  const cells = new Uint8Array(columns * Math.ceil(height / DENSE_SPACING_PX));
  let shown = 0;
  let occupied = 0;
  for (let i = 0; i < xy.length; i += 2) {
    const x = xy[i];
    const y = xy[i + 1];
    if (!(x >= 0 && y >= 0 && x < width && y < height)) continue;
    ++shown;
    const cell = Math.floor(y / DENSE_SPACING_PX) * columns + Math.floor(x / DENSE_SPACING_PX);
    if (!cells[cell]) {
      cells[cell] = 1;
      ++occupied;
    }
  }
  return shown > 1 && shown > PACKED * occupied;
}

/** A square of `side` device pixels about its pixel, in discStamp()'s form. */
function squareStamp(side) {
  const out = [];
  const from = -Math.floor((side - 1) / 2);
  for (let dy = from; dy < from + side; dy++) for (let dx = from; dx < from + side; dx++) out.push(dx, dy, 255);
  return out;
}

/**
 * A disc of radius `r` device pixels as [dx, dy, alpha, ...] about the pixel it is centred in,
 * alpha the share of 4x4 samples of the pixel inside it: an antialiased dot to stamp.
 */
function discStamp(r) {
  const out = [];
  const reach = Math.ceil(r + 0.5);
  for (let dy = -reach; dy <= reach; dy++) {
    for (let dx = -reach; dx <= reach; dx++) {
      let inside = 0;
      for (let sy = 0; sy < 4; sy++) {
        for (let sx = 0; sx < 4; sx++) {
          const x = dx + (sx + 0.5) / 4 - 0.5;
          const y = dy + (sy + 0.5) / 4 - 0.5;
          if (x * x + y * y <= r * r) ++inside;
        }
      }
      if (inside > 0) out.push(dx, dy, Math.round((255 * inside) / 16));
    }
  }
  return out;
}

export class Raster {
  /** @param {HTMLCanvasElement} canvas */
  constructor(canvas) {
    this.canvas = canvas;
    this.context = canvas.getContext('2d');
    this.cache = null;  // the points but the dragged one, while a drag lasts
    this.scene = null;
    this.pointRadiusPx = RADIUS_PX;
    // What the last drawing painted, for inspection (the browser tests read it).
    canvas.drawnPoints = [];
  }

  /** Sizes the backing store to the element's size on the screen, in device pixels. */
  fit() {
    const ratio = window.devicePixelRatio || 1;
    const width = Math.max(1, Math.round(this.canvas.clientWidth * ratio));
    const height = Math.max(1, Math.round(this.canvas.clientHeight * ratio));
    if (this.canvas.width !== width || this.canvas.height !== height) {
      this.canvas.width = width;
      this.canvas.height = height;
    }
    return ratio;
  }

  /**
   * Paints `scene`: { points (data), frame, view ({ k, ox, oy }: screen px = display * k + offset),
   * picture (an <img> and its size, or null), showPoints }.
   */
  draw(scene) {
    this.cache = null;
    this.scene = scene;
    const ratio = this.fit();
    const ctx = this.context;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    this.drawPicture(scene);
    const points = scene.points;
    this.xy = screenPositions(points, scene);
    const dense = packed(this.xy, this.canvas.clientWidth, this.canvas.clientHeight);
    this.dense = dense;
    this.canvas.classList.toggle('dense', dense);
    this.pointRadiusPx = dense ? DENSE_SIZE_PX : points.length > MANY_POINTS ? RADIUS_PX / 2 : RADIUS_PX;
    this.canvas.drawnPoints = scene.showPoints ? points : [];
    if (scene.showPoints) this.drawPoints(-1);
  }

  screenMapping({ frame, view }) {
    const { k, ox, oy } = view;
    return (p) => {
      const [u, v] = toFrame(p, frame);
      return [u * k + ox, v * k + oy];
    };
  }

  drawPicture({ picture, frame, view }) {
    if (!picture?.image?.complete || !picture.image.naturalWidth) return;
    const at = this.screenMapping({ frame, view });
    const [x0, y0] = at([-0.5, -0.5]);
    const [x1, y1] = at([picture.image.naturalWidth - 0.5, picture.image.naturalHeight - 0.5]);
    const ctx = this.context;
    ctx.imageSmoothingEnabled = Math.abs(x1 - x0) / picture.image.naturalWidth < PIXELATED_FROM;
    ctx.drawImage(picture.image, Math.min(x0, x1), Math.min(y0, y1), Math.abs(x1 - x0), Math.abs(y1 - y0));
  }

  // Every dot on the screen stamped into one image of the canvas's size, which is then painted
  // over the picture: a path of 50,000 arcs would take the canvas longer than a frame.
  drawPoints(skip) {
    const width = this.canvas.width;
    const height = this.canvas.height;
    if (!this.dots || this.dots.width !== width || this.dots.height !== height) {
      this.dots = new ImageData(width, height);
      this.dotCanvas = document.createElement('canvas');
      this.dotCanvas.width = width;
      this.dotCanvas.height = height;
    } else {
      this.dots.data.fill(0);
    }
    const ratio = width / Math.max(1, this.canvas.clientWidth);
    // Packed points are squares of whole device pixels: four writes each rather than a disc's 25.
    const side = Math.max(1, Math.round(DENSE_SIZE_PX * ratio));
    const stamp = this.dense ? squareStamp(side) : discStamp(this.pointRadiusPx * ratio);
    const [red, green, blue] = RGB[this.dense ? DENSE_INK : INK];
    const data = this.dots.data;
    const xy = this.xy;
    for (let i = 0; 2 * i < xy.length; i++) {
      if (i === skip) continue;
      const cx = Math.floor(xy[2 * i] * ratio);
      const cy = Math.floor(xy[2 * i + 1] * ratio);
      if (!(cx > -8 && cy > -8 && cx < width + 8 && cy < height + 8)) continue;
      for (let k = 0; k < stamp.length; k += 3) {
        const x = cx + stamp[k];
        const y = cy + stamp[k + 1];
        if (x < 0 || y < 0 || x >= width || y >= height) continue;
        const at = 4 * (y * width + x);
        if (data[at + 3] >= stamp[k + 2]) continue;
        data[at] = red;
        data[at + 1] = green;
        data[at + 2] = blue;
        data[at + 3] = stamp[k + 2];
      }
    }
    this.dotCanvas.getContext('2d').putImageData(this.dots, 0, 0);
    const ctx = this.context;
    ctx.save();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(this.dotCanvas, 0, 0);
    ctx.restore();
  }

  /**
   * Paints point `index` of the last scene at `point` (data): the first call of a drag keeps the
   * other points in a copy, later ones paint that copy and the one dot.
   */
  drawDragged(index, point) {
    const scene = this.scene;
    if (!scene?.showPoints) return;
    const ctx = this.context;
    const ratio = window.devicePixelRatio || 1;
    const at = this.screenMapping(scene);
    if (!this.cache) {
      this.cache = document.createElement('canvas');
      this.cache.width = this.canvas.width;
      this.cache.height = this.canvas.height;
      const copy = this.cache.getContext('2d');
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
      ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
      this.drawPicture(scene);
      this.drawPoints(index);
      copy.drawImage(this.canvas, 0, 0);
    }
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    ctx.drawImage(this.cache, 0, 0);
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    const r = this.pointRadiusPx;
    const [x, y] = at(point);
    ctx.beginPath();
    if (this.dense) ctx.rect(x - r / 2, y - r / 2, r, r);
    else ctx.arc(x, y, r, 0, 2 * Math.PI);
    ctx.fillStyle = this.dense ? DENSE_INK : INK;
    ctx.fill();
  }
}
