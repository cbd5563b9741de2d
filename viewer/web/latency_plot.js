// The rolling latency plot: the last 10 s of the ticks' latency_ms drawn into a canvas, with
// a dashed line at the median, and the p50 and max written beside it.

import { formatNumber } from './number_format.js';

const WINDOW_MS = 10000;
const CSS_WIDTH = 300;  // the canvas's size on the page (style.css: canvas#latency)
const CSS_HEIGHT = 80;

// The smallest of 1, 2, 2.5, 5 and 10 times a power of ten at or above x: the plot's top.
function niceCeiling(x) {
  const e = Math.pow(10, Math.floor(Math.log10(x)));
  for (const m of [1, 2, 2.5, 5, 10]) if (m * e >= x) return m * e;
  return 10 * e;
}

export class LatencyPlot {
  // canvas: the <canvas> to draw into; figures: the element that gets the p50 and max text.
  constructor(canvas, figures) {
    this.canvas = canvas;
    this.context = canvas.getContext('2d');
    this.figures = figures;
    this.samples = [];   // {t, v}: performance.now() and latency_ms, over the last 10 s
    this.dirty = true;   // a sample came or went since the last draw
    this.lastDrawn = 0;  // when drawIfDue last drew
  }

  // A new stream: its latencies are not comparable with the last one's.
  clear() {
    this.samples.length = 0;
    this.dirty = true;
  }

  add(now, latencyMs) {
    this.samples.push({ t: now, v: latencyMs });
    this.trim(now);  // here too: a tab in the background draws nothing, but ticks still come
    this.dirty = true;
  }

  trim(now) {
    while (this.samples.length && this.samples[0].t < now - WINDOW_MS) this.samples.shift();
  }

  // How many samples the plot shows now (the page state for tests).
  get count() {
    return this.samples.length;
  }

  // Called every animation frame: draws at most 10 times a second, and at least once a second
  // so that old samples scroll out when no new ones come.
  drawIfDue(now) {
    if (now - this.lastDrawn > 100 && (this.dirty || now - this.lastDrawn > 1000)) {
      this.lastDrawn = now;
      this.dirty = false;
      this.draw(now);
    }
  }

  draw(now) {
    this.trim(now);
    const latency = this.samples;
    const plot = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const cssW = CSS_WIDTH;
    const cssH = CSS_HEIGHT;
    if (plot.width !== Math.round(cssW * dpr)) {
      plot.width = Math.round(cssW * dpr);
      plot.height = Math.round(cssH * dpr);
    }
    const g = this.context;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, cssW, cssH);
    const figures = this.figures;
    if (!latency.length) {
      g.fillStyle = '#8a93a1';
      g.font = '11px system-ui, sans-serif';
      g.fillText('no latency figures in the last 10 s', 8, cssH / 2 + 4);
      figures.textContent = 'p50 – · max –';
      return;
    }
    const values = latency.map((s) => s.v).sort((a, b) => a - b);
    const p50 = values[Math.floor((values.length - 1) / 2)];
    const max = values[values.length - 1];
    const top = niceCeiling(Math.max(max * 1.1, 0.05));
    const y = (v) => cssH - 2 - (Math.max(0, v) / top) * (cssH - 14);
    const x = (t) => ((t - (now - WINDOW_MS)) / WINDOW_MS) * cssW;
    // Grid: the top value and the middle.
    g.strokeStyle = '#2b313b';
    g.lineWidth = 1;
    g.beginPath();
    for (const v of [top / 2, top]) { g.moveTo(0, Math.round(y(v)) + 0.5); g.lineTo(cssW, Math.round(y(v)) + 0.5); }
    g.stroke();
    // p50.
    g.strokeStyle = 'rgba(255, 138, 61, 0.8)';
    g.setLineDash([4, 3]);
    g.beginPath();
    g.moveTo(0, y(p50)); g.lineTo(cssW, y(p50));
    g.stroke();
    g.setLineDash([]);
    // The samples.
    g.strokeStyle = '#4fc3f7';
    g.lineWidth = 1.25;
    g.beginPath();
    latency.forEach((s, i) => (i ? g.lineTo(x(s.t), y(s.v)) : g.moveTo(x(s.t), y(s.v))));
    g.stroke();
    g.fillStyle = '#8a93a1';
    g.font = '10px system-ui, sans-serif';
    g.fillText(`${top} ms`, 4, 10);
    figures.textContent = `p50 ${formatNumber(p50, 2)} ms · max ${formatNumber(max, 2)} ms · ${latency.length} ticks`;
  }
}
