// The timeline under the view and the charts below it: the generation slider, the replay of the
// generations (play / pause), and the per-generation charts of the selected run with the
// compared run's curves dashed over them.

import { drawChart } from './chart.js';
import { $, el } from './page.js';
import * as T from './transforms.js';

const PLAY_STEP_MS = 350;
const COLORS = { run: '#5aa9ff', compare: '#ff9f43' };
const CHARTS = [
  { id: 'chart-best', key: 'best' },
  { id: 'chart-mean', key: 'mean' },
  { id: 'chart-unique', key: 'unique', integer: true },
];

/** The slider, replay and charts. `context`: `state` (the page state: `view`, `follow`, `note`
 * and `playTimer` are set here, `record`, `compareRecord`, `runId` and `compareId` read),
 * `debug` (window.__graspga: `chartPoints`, `compareChartPoints`), `renderGrasp()` (draws the
 * grasp `state.view` names) and `setHashGrasp(grasp)` (navigation.js). Returns the functions
 * main.js and selected-run.js call. */
export function createTimeline({ state, debug, renderGrasp, setHashGrasp }) {
  /** The generation the slider shows: the one shown, else the newest (null: none yet). */
  function sliderGeneration() {
    const generations = state.record?.generations ?? [];
    if (state.view?.kind === 'generation') return state.view.generation;
    return generations.at(-1)?.generation ?? null;
  }

  function renderSlider() {
    const slider = $('#generation-slider');
    const generations = state.record?.generations ?? [];
    const g = sliderGeneration();
    slider.disabled = generations.length < 2;
    $('#play').disabled = generations.length < 2;
    slider.max = String(generations.at(-1)?.generation ?? 0);
    slider.value = String(g ?? 0);
    const entry = generations.find((x) => x.generation === g);
    $('#generation-label').textContent = entry
      ? `generation ${g} / ${state.record.search.generations ?? generations.at(-1).generation} · ` +
        `best ε ${T.formatEpsilon(entry.best_epsilon)}`
      : '—';
  }

  function renderCharts() {
    const primary = T.chartSeries(state.record);
    const other = state.compareRecord && state.compareId !== state.runId
      ? T.chartSeries(state.compareRecord) : null;
    const marker = sliderGeneration();
    let drawn = 0;
    for (const chart of CHARTS) {
      const canvas = document.getElementById(chart.id);
      const series = [{ color: COLORS.run, points: primary[chart.key] }];
      if (other) series.push({ color: COLORS.compare, dashed: true, points: other[chart.key] });
      const count = drawChart(canvas, { title: canvas.dataset.title, series, marker,
        integer: chart.integer });
      if (chart.key === 'best') drawn = count;
    }
    debug.chartPoints = state.record ? drawn : 0;
    debug.compareChartPoints = other ? other.best.length : 0;
    const label = (record) => `#${record.id} ${record.object.name} · ${record.search.method}`;
    const entries = [];
    if (state.record) entries.push([COLORS.run, false, label(state.record)]);
    if (other) entries.push([COLORS.compare, true, label(state.compareRecord)]);
    $('#chart-legend').replaceChildren(...entries.map(([color, dashed, text]) => el('span', {},
      el('span', { className: `legend-line${dashed ? ' dashed' : ''}`, style: `border-color:${color}` }),
      text)));
  }

  // -- generation replay -------------------------------------------------------------------------
  function showGeneration(generation) {
    const last = state.record?.generations.at(-1)?.generation;
    state.view = { kind: 'generation', generation };
    state.follow = generation === last;
    state.note = '';
    renderSlider();
    renderCharts();
    renderGrasp();
    setHashGrasp(null);
  }

  function stopPlaying() {
    clearInterval(state.playTimer);
    state.playTimer = null;
    $('#play').textContent = '▶';
  }

  function togglePlay() {
    if (state.playTimer) {
      stopPlaying();
      return;
    }
    const generations = state.record?.generations ?? [];
    if (generations.length < 2) return;
    let g = sliderGeneration();
    if (g >= generations.at(-1).generation) g = generations[0].generation - 1;
    $('#play').textContent = '❚❚';
    state.playTimer = setInterval(() => {
      const next = state.record.generations.find((entry) => entry.generation > g);
      if (!next) {
        stopPlaying();
        return;
      }
      g = next.generation;
      showGeneration(g);
    }, PLAY_STEP_MS);
  }

  return { sliderGeneration, renderSlider, renderCharts, showGeneration, stopPlaying, togglePlay };
}
