// Line charts per generation on a 2D canvas: axes with round ticks, one line per run (the
// compared run dashed) and a marker at the shown generation. The legend is the page's.

import { niceTicks } from './transforms.js';

const THEME = {
  background: '#202226',
  grid: '#33363c',
  axis: '#8b919a',
  text: '#c9ced6',
  marker: 'rgba(255, 255, 255, 0.35)',
  font: '11px system-ui, sans-serif',
  titleFont: '600 12px system-ui, sans-serif',
};

function formatTick(value, step) {
  if (value === 0) return '0';
  const magnitude = Math.abs(value);
  if (magnitude >= 1e4 || (magnitude < 1e-2 && step < 1e-2)) return value.toExponential(1);
  const decimals = Math.max(0, Math.min(6, -Math.floor(Math.log10(step || 1))));
  return value.toFixed(decimals);
}

/** Draws `series` ([{color, dashed, points: [[x, y], ...]}]) into `canvas`, sized to its
 * CSS box. Returns how many points of the first series were drawn. */
export function drawChart(canvas, { title, series, marker = null, integer = false }) {
  const ratio = window.devicePixelRatio || 1;
  const width = Math.max(1, canvas.clientWidth);
  const height = Math.max(1, canvas.clientHeight);
  if (canvas.width !== Math.round(width * ratio) || canvas.height !== Math.round(height * ratio)) {
    canvas.width = Math.round(width * ratio);
    canvas.height = Math.round(height * ratio);
  }
  const g = canvas.getContext('2d');
  g.setTransform(ratio, 0, 0, ratio, 0, 0);
  g.fillStyle = THEME.background;
  g.fillRect(0, 0, width, height);
  g.font = THEME.titleFont;
  g.fillStyle = THEME.text;
  g.textBaseline = 'top';
  g.textAlign = 'left';
  g.fillText(title, 10, 8);

  const all = series.flatMap((s) => s.points);
  if (all.length === 0) {
    g.font = THEME.font;
    g.fillStyle = THEME.axis;
    g.textAlign = 'center';
    g.textBaseline = 'middle';
    g.fillText('no generations yet', width / 2, height / 2);
    return 0;
  }
  const xs = all.map((p) => p[0]);
  const ys = all.map((p) => p[1]);
  const xMax = Math.max(1, ...xs);
  let yMin = Math.min(0, ...ys);
  let yMax = Math.max(...ys);
  if (yMax <= yMin) yMax = yMin + (integer ? 1 : 1e-3);
  yMax += (yMax - yMin) * 0.06;
  const yTicks = niceTicks(yMin, yMax, 4).filter((t) => !integer || Number.isInteger(t));
  const xTicks = niceTicks(0, xMax, Math.min(6, xMax)).filter(Number.isInteger);

  g.font = THEME.font;
  const yStep = yTicks.length > 1 ? yTicks[1] - yTicks[0] : yMax;
  const labelWidth = Math.max(...yTicks.map((t) => g.measureText(formatTick(t, yStep)).width), 10);
  const plot = { left: 14 + labelWidth, right: width - 12, top: 30, bottom: height - 24 };
  const px = (x) => plot.left + (x / xMax) * (plot.right - plot.left);
  const py = (y) => plot.bottom - ((y - yMin) / (yMax - yMin)) * (plot.bottom - plot.top);

  g.strokeStyle = THEME.grid;
  g.lineWidth = 1;
  g.fillStyle = THEME.axis;
  g.textAlign = 'right';
  g.textBaseline = 'middle';
  for (const t of yTicks) {
    const y = Math.round(py(t)) + 0.5;
    g.beginPath();
    g.moveTo(plot.left, y);
    g.lineTo(plot.right, y);
    g.stroke();
    g.fillText(formatTick(t, yStep), plot.left - 5, y);
  }
  g.textAlign = 'center';
  g.textBaseline = 'top';
  for (const t of xTicks) g.fillText(String(t), px(t), plot.bottom + 5);
  g.strokeStyle = THEME.axis;
  g.beginPath();
  g.moveTo(plot.left + 0.5, plot.top);
  g.lineTo(plot.left + 0.5, plot.bottom + 0.5);
  g.lineTo(plot.right, plot.bottom + 0.5);
  g.stroke();

  if (marker !== null) {
    g.strokeStyle = THEME.marker;
    g.setLineDash([3, 3]);
    g.beginPath();
    g.moveTo(Math.round(px(marker)) + 0.5, plot.top);
    g.lineTo(Math.round(px(marker)) + 0.5, plot.bottom);
    g.stroke();
    g.setLineDash([]);
  }

  for (const s of series) {
    g.strokeStyle = s.color;
    g.fillStyle = s.color;
    g.lineWidth = 1.75;
    g.setLineDash(s.dashed ? [6, 4] : []);
    g.beginPath();
    s.points.forEach(([x, y], i) => (i ? g.lineTo(px(x), py(y)) : g.moveTo(px(x), py(y))));
    g.stroke();
    g.setLineDash([]);
    if (s.points.length <= 60) {
      for (const [x, y] of s.points) {
        g.beginPath();
        g.arc(px(x), py(y), 2.2, 0, 2 * Math.PI);
        g.fill();
      }
    }
  }

  return series[0]?.points.length ?? 0;
}
