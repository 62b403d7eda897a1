// mudcrack dashboard: a single-page app over mudcrackd's JSON API (docs/http-api.md). Views by URL hash:
// #/signin, #/jobs (the list), #/job/ID (plots, crack maps, summary, downloads, log), #/compare/ID,ID,…,
// #/studies (the list), #/study/ID (its children's table, the aggregate or a calibration's fit, a plot).
// The token lives in this tab's sessionStorage and travels only in the Authorization header. Running
// jobs are polled every POLL_MS; the DOM is built with textContent (no HTML from data).
'use strict';

const POLL_MS = 2000;
const TOKEN_KEY = 'mudcrack.token';
const COLORS = ['#8a5a2b', '#1f77b4', '#2ca02c', '#d62728', '#9467bd', '#17becf', '#e377c2', '#7f7f7f'];
const FINAL = new Set(['SUCCEEDED', 'FAILED', 'CANCELLED']);

let me = null;          // {user, admin} of the token
let timer = null;       // the current view's poll
let polling = false;    // false once the current view has nothing more to poll
let viewToken = 0;      // bumps on every view change, so stale polls stop
const charts = {};      // canvas id → Chart
const mapUrls = {};     // "job/name/mtime" → blob URL of a crack map

// ---------- helpers

const $ = (sel) => document.querySelector(sel);

function el(tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return e;
}

function show(id) {
  for (const v of document.querySelectorAll('.view')) v.hidden = v.id !== id;
}

function setError(id, message) {
  const e = $(id);
  e.textContent = message || '';
  e.hidden = !message;
}

function fmt(v, digits = 2) {
  return v === null || v === undefined || Number.isNaN(v) ? '—' : Number(v).toFixed(digits);
}

function duration(s) {
  if (s === null || s === undefined || s < 0) return '—';
  s = Math.round(s);
  if (s < 60) return s + ' s';
  if (s < 3600) return Math.floor(s / 60) + ' min ' + (s % 60) + ' s';
  return Math.floor(s / 3600) + ' h ' + Math.floor((s % 3600) / 60) + ' min';
}

function bytes(n) {
  if (n < 1024) return n + ' B';
  if (n < 1024 * 1024) return (n / 1024).toFixed(1) + ' KiB';
  return (n / 1024 / 1024).toFixed(1) + ' MiB';
}

function when(ms) {
  return ms > 0 ? new Date(ms).toLocaleString() : '—';
}

class ApiError extends Error {
  constructor(status, code, message) {
    super(message);
    this.status = status;
    this.code = code;
  }
}

// fetch with the token; JSON (or a Blob with asBlob); throws ApiError with the server's message
async function api(path, { method = 'GET', asBlob = false, asText = false } = {}) {
  const token = sessionStorage.getItem(TOKEN_KEY) || '';
  let res;
  try {
    res = await fetch(path, { method, headers: { Authorization: 'Bearer ' + token }, cache: 'no-store' });
  } catch (e) {
    throw new ApiError(0, 'UNAVAILABLE', 'the daemon did not answer (' + e.message + ')');
  }
  if (!res.ok) {
    let code = 'HTTP_' + res.status, message = res.statusText;
    try {
      const body = await res.json();
      code = body.error.code;
      message = body.error.message;
    } catch (e) { /* not JSON */ }
    if (res.status === 401 && path !== '/api/v1/whoami') signOut('The server refused the token (' + message + '); sign in again.');
    throw new ApiError(res.status, code, message);
  }
  return asBlob ? res.blob() : asText ? res.text() : res.json();
}

function signOut(message) {
  sessionStorage.removeItem(TOKEN_KEY);
  me = null;
  location.hash = '#/signin';
  route().then(() => setError('#signin-error', message));
}

// ---------- charts

// a chart of x–y datasets (x linear: time unless xTitle says otherwise); a dataset with `points` is drawn
// as markers without a line, one with `markers` as a line with markers; yType 'logarithmic' for a log y axis
function lineChart(id, yTitle, datasets, y2Title, xTitle = 'time [h]', yType = 'linear') {
  const scales = {
    x: { type: 'linear', title: { display: true, text: xTitle } },
    y: { type: yType, title: { display: true, text: yTitle } },
  };
  if (y2Title) scales.y2 = { position: 'right', title: { display: true, text: y2Title }, grid: { drawOnChartArea: false } };
  const canvas = document.querySelector('#' + id + ' canvas');
  if (charts[id]) charts[id].destroy();
  charts[id] = new Chart(canvas, {
    type: 'line',
    data: { datasets: datasets.map((d, k) => ({
      label: d.label, data: [], borderColor: d.color || COLORS[k % COLORS.length], backgroundColor: d.color || COLORS[k % COLORS.length],
      borderWidth: 1.6, pointRadius: d.points || d.markers ? 4 : 0, showLine: !d.points, stepped: d.stepped || false,
      yAxisID: d.axis || 'y', borderDash: d.dash || [],
    })) },
    options: {
      animation: false, responsive: true, maintainAspectRatio: false, parsing: false,
      interaction: { mode: 'nearest', axis: 'x', intersect: false },
      plugins: { legend: { position: 'bottom', labels: { boxWidth: 14 } } },
      scales,
    },
  });
  return charts[id];
}

// sets dataset k's points; the plot's element carries the number of points (data-points) for tests
function setPoints(id, lists) {
  const c = charts[id];
  lists.forEach((pts, k) => { c.data.datasets[k].data = pts; });
  c.update('none');
  $('#' + id).dataset.points = String(Math.max(0, ...lists.map((p) => p.length)));
}

function destroyCharts() {
  for (const k of Object.keys(charts)) { charts[k].destroy(); delete charts[k]; }
}

// ---------- sign in

async function viewSignin() {
  show('view-signin');
  $('#nav').hidden = true;
  $('#token').value = '';
  $('#token').focus();
}

async function signIn(ev) {
  ev.preventDefault();
  const token = $('#token').value.trim();
  if (!token) return;
  sessionStorage.setItem(TOKEN_KEY, token);
  try {
    me = await api('/api/v1/whoami');
  } catch (e) {
    sessionStorage.removeItem(TOKEN_KEY);
    setError('#signin-error', e.status === 401 ? 'The server refused this token (' + e.message + ').' : e.message);
    return;
  }
  setError('#signin-error', '');
  location.hash = '#/jobs';
}

// ---------- job list

function stateBadge(state, id) {
  const s = el('span', { class: 'state ' + state, text: state });
  if (id) s.id = id;
  return s;
}

function progressCell(job) {
  const pct = Math.round((job.progress.fraction || 0) * 100);
  const bar = el('span', { class: 'bar' }, el('span'));
  bar.firstChild.style.width = pct + '%';
  return el('td', {}, bar, pct + ' %');
}

async function viewJobs(token) {
  show('view-jobs');
  const selected = new Set();
  const button = $('#compare-selected');
  button.onclick = () => { location.hash = '#/compare/' + [...selected].join(','); };
  const refresh = async () => {
    let body;
    try {
      body = await api('/api/v1/jobs?all=1&page_size=200');
      setError('#jobs-error', '');
    } catch (e) {
      setError('#jobs-error', 'Cannot list the jobs: ' + e.message);
      return;
    }
    if (token !== viewToken) return;
    const tbody = $('#jobs-table tbody');
    tbody.replaceChildren();
    for (const j of body.jobs) {
      const box = el('input', { type: 'checkbox', 'aria-label': 'compare job ' + j.id });
      box.checked = selected.has(j.id);
      box.addEventListener('change', () => {
        if (box.checked) selected.add(j.id); else selected.delete(j.id);
        button.disabled = selected.size < 2;
      });
      const p = j.progress;
      const eta = FINAL.has(j.state) ? '' : j.state === 'QUEUED' ? (j.queue_position ? '#' + j.queue_position + ' in queue' : 'queued') : duration(p.eta_s);
      tbody.append(el('tr', { 'data-job-id': j.id, 'data-state': j.state },
        el('td', {}, box),
        el('td', {}, el('a', { href: '#/job/' + j.id, text: j.id })),
        el('td', { text: j.name || '' }),
        el('td', { text: j.owner }),
        el('td', { text: j.preset || j.scene }),
        el('td', {}, stateBadge(j.state)),
        progressCell(j),
        el('td', { class: 'num', text: fmt(p.time_h) }),
        el('td', { class: 'num', text: fmt(p.w_mean_pct, 1) }),
        el('td', { class: 'num', text: String(p.microcracks_soil_soil + p.microcracks_soil_boundary) }),
        el('td', { class: 'num', text: String(p.blocks) }),
        el('td', { text: eta }),
        el('td', { text: when(j.submit_time_ms) })));
    }
    for (const id of [...selected]) if (!body.jobs.some((j) => j.id === id)) selected.delete(id);
    button.disabled = selected.size < 2;
    $('#jobs-empty').hidden = body.jobs.length > 0;
    $('#jobs-count').textContent = body.jobs.length + ' of ' + body.total_size + (me && me.admin ? ' (all users)' : '');
  };
  await poll(token, refresh);
}

// ---------- one job

function factsLine(j) {
  const p = j.progress;
  const parts = ['owner ' + j.owner, 'preset ' + (j.preset || j.scene), j.threads + ' thread(s)'];
  if (j.particles) parts.push(j.particles + ' particles');
  parts.push(fmt(p.time_h) + ' h simulated', 'w ' + fmt(p.w_mean_pct, 1) + ' %',
    Math.round((p.fraction || 0) * 100) + ' % done');
  if (j.state === 'RUNNING') parts.push('ETA ' + duration(p.eta_s));
  if (j.state === 'QUEUED' && j.queue_position) parts.push('#' + j.queue_position + ' in queue');
  if (j.stopped_by) parts.push('stopped by ' + j.stopped_by);
  if (j.error) parts.push(j.error.code + ': ' + j.error.message);
  return parts.join(' · ');
}

function summaryRows(d) {
  const rows = [];
  const c = d.cracks, h = d.crack_history, s = d.summary;
  if (s) {
    rows.push(['final time', fmt(s.time_h) + ' h'], ['final mean w', fmt(s.w_mean_pct) + ' %'],
      ['particles / bonds', s.particles + ' / ' + s.bonds], ['engine wall time', duration(s.wall_s)], ['status', s.status]);
  }
  rows.push(['micro-cracks soil–soil', c.soil_soil], ['micro-cracks soil–boundary', c.soil_boundary],
    ['tensile / shear / mixed', c.tensile + ' / ' + c.shear + ' / ' + c.mixed],
    ['first micro-crack', c.first_crack_time_h === null ? '—' : fmt(c.first_crack_time_h) + ' h at w ' + fmt(c.first_crack_w_pct) + ' %'],
    ['first detachment', c.first_detach_time_h === null ? '—' : fmt(c.first_detach_time_h) + ' h at w ' + fmt(c.first_detach_w_pct) + ' %'],
    ['first macro-crack', h.first_macro_crack ? fmt(h.first_macro_crack.time_h) + ' h at w ' + fmt(h.first_macro_crack.w_mean_pct) + ' %' : '—'],
    ['blocks (initial → max)', h.initial_blocks + ' → ' + h.max_blocks]);
  if (s) rows.push(['crack intensity factor', fmt(s.crack_intensity, 4)], ['blocks at the end', s.blocks]);
  return rows;
}

function cumulativeByMode(breaks, endH) {
  const modes = ['tensile', 'shear', 'mixed'];
  const out = modes.map(() => [{ x: 0, y: 0 }]);
  const n = [0, 0, 0];
  for (const b of breaks) {
    const k = modes.indexOf(b.mode);
    if (k < 0) continue;
    n[k] += 1;
    out[k].push({ x: b.time_h, y: n[k] });
  }
  if (endH > 0) out.forEach((pts, k) => pts.push({ x: Math.max(endH, pts[pts.length - 1].x), y: n[k] }));
  return out;
}

async function fetchBlobUrl(jobId, a) {
  const key = jobId + '/' + a.name + '/' + a.modify_time_ms + '/' + a.size_bytes;
  if (!mapUrls[key]) {
    const blob = await api('/api/v1/jobs/' + jobId + '/artefacts/' + encodeURIComponent(a.name).replace(/%2F/g, '/'), { asBlob: true });
    mapUrls[key] = URL.createObjectURL(blob);
  }
  return mapUrls[key];
}

async function download(jobId, a) {
  try {
    const url = await fetchBlobUrl(jobId, a);
    const link = el('a', { href: url, download: a.name.replace(/\//g, '_') });
    document.body.append(link);
    link.click();
    link.remove();
  } catch (e) {
    setError('#job-action-error', 'Download of ' + a.name + ' failed: ' + e.message);
  }
}

function mapLabel(name) {
  const m = /^crack_map_w([0-9.]+)\.png$/.exec(name);
  if (m) return 'at mean w = ' + m[1] + ' %';
  if (name === 'crack_map_final.png') return 'final';
  return name;
}

function mapOrder(name) {
  const m = /^crack_map_w([0-9.]+)\.png$/.exec(name);
  return m ? -parseFloat(m[1]) : 0;  // wettest first, final last
}

async function renderMaps(jobId, artefacts) {
  const maps = artefacts.filter((a) => /^crack_map_.*\.png$/.test(a.name)).sort((a, b) => mapOrder(a.name) - mapOrder(b.name));
  const box = $('#crack-maps');
  if (!maps.length) return;
  const figures = [];
  for (const a of maps) {
    const url = await fetchBlobUrl(jobId, a);
    const existing = box.querySelector('img[data-name="' + CSS.escape(a.name) + '"]');
    if (existing && existing.src === url) { figures.push(existing.parentElement); continue; }
    figures.push(el('figure', {}, el('img', { src: url, alt: 'crack map ' + mapLabel(a.name), 'data-name': a.name }),
      el('figcaption', { text: mapLabel(a.name) })));
  }
  box.replaceChildren(...figures);
}

function renderArtefacts(jobId, artefacts) {
  const ul = $('#job-artefacts');
  ul.replaceChildren(...artefacts.map((a) => el('li', {},
    el('a', { href: '#', 'data-name': a.name, onclick: (ev) => { ev.preventDefault(); download(jobId, a); }, text: a.name }),
    el('span', { class: 'size', text: bytes(a.size_bytes) }))));
  if (!artefacts.length) ul.append(el('li', { class: 'muted', text: 'No files yet.' }));
}

async function viewJob(token, id) {
  show('view-job');
  setError('#job-error', '');
  setError('#job-action-error', '');
  $('#job-body').hidden = true;
  $('#crack-maps').replaceChildren(el('p', { class: 'muted', text: 'None yet: a map is drawn when the mean w reaches each target, and at the end.' }));
  destroyCharts();
  lineChart('plot-w', 'w [%]', [{ label: 'mean' }, { label: 'top' }, { label: 'bottom' }]);
  lineChart('plot-type', 'micro-cracks', [{ label: 'soil–soil' }, { label: 'soil–boundary' }]);
  lineChart('plot-mode', 'micro-cracks', [{ label: 'tensile' }, { label: 'shear' }, { label: 'mixed' }], null);
  lineChart('plot-blocks', 'blocks', [{ label: 'blocks', stepped: true }, { label: 'crack intensity factor', axis: 'y2' }], 'CIF');
  let series = [], attempts = -1, done = false;
  const refresh = async () => {
    let d, part, events, files;
    try {
      d = await api('/api/v1/jobs/' + id + '?max_points=1');
    } catch (e) {
      if (token !== viewToken) return;
      $('#job-body').hidden = true;
      setError('#job-error', e.status === 404 ? 'Job ' + id + ' not found (' + e.message + ').' : e.status === 400 ? e.message : 'Cannot load job ' + id + ': ' + e.message);
      stopPolling();
      return;
    }
    const j = d.job;
    try {
      // the series from where we are (all again after a resume dropped rows past its checkpoint)
      if (j.attempts !== attempts) { series = []; attempts = j.attempts; }
      part = await api('/api/v1/jobs/' + id + '/series?from=' + series.length);
      if (part.total < series.length) { series = []; part = await api('/api/v1/jobs/' + id + '/series'); }
      series = series.concat(part.series);
      events = await api('/api/v1/jobs/' + id + '/events?max_breaks=20000');
      files = await api('/api/v1/jobs/' + id + '/artefacts');
    } catch (e) {
      if (token === viewToken) setError('#job-action-error', e.message);
      return;
    }
    if (token !== viewToken) return;
    $('#job-body').hidden = false;
    $('#job-title').textContent = 'Job ' + j.id + (j.name ? ' — ' + j.name : '');
    const badge = $('#job-state');
    badge.className = 'state ' + j.state;
    badge.textContent = j.state;
    $('#job-facts').textContent = factsLine(j);
    $('#job-progress-bar').style.width = Math.round((j.progress.fraction || 0) * 100) + '%';
    const own = me && me.user === j.owner;
    $('#job-cancel').hidden = !own || FINAL.has(j.state);
    $('#job-resubmit').hidden = !own;
    const xy = (key) => series.map((s) => ({ x: s.time_h, y: s[key] }));
    setPoints('plot-w', [xy('w_mean_pct'), xy('w_top_pct'), xy('w_bottom_pct')]);
    setPoints('plot-type', [xy('microcracks_soil_soil'), xy('microcracks_soil_boundary')]);
    const endH = series.length ? series[series.length - 1].time_h : 0;
    setPoints('plot-mode', cumulativeByMode(events.breaks, events.breaks.length < events.breaks_total ? 0 : endH));
    $('#plot-mode').dataset.breaksShown = events.breaks.length + ' of ' + events.breaks_total;
    setPoints('plot-blocks', [xy('blocks'), xy('crack_intensity')]);
    const table = $('#job-summary');
    table.replaceChildren(...summaryRows(d).map(([k, v]) => el('tr', {}, el('th', { text: k }), el('td', { text: String(v) }))));
    renderArtefacts(id, files.artefacts);
    $('#job-log').replaceChildren(...events.log.map((l) => el('tr', {}, el('td', { text: when(l.time_ms) }), el('td', { text: l.kind }), el('td', { text: l.message }))));
    try {
      await renderMaps(id, files.artefacts);
    } catch (e) {
      setError('#job-action-error', 'Cannot load a crack map: ' + e.message);
    }
    if (FINAL.has(j.state)) {
      if (done) stopPolling();  // one more pass after the final state picks up the last files
      done = true;
    }
  };
  const act = async (what) => {
    setError('#job-action-error', '');
    if (what === 'cancel' && !confirm('Cancel job ' + id + '?')) return;
    try {
      const r = await api('/api/v1/jobs/' + id + '/' + what, { method: 'POST' });
      if (what === 'resubmit') location.hash = '#/job/' + r.job.id;  // a cancel shows at the next poll
    } catch (e) {
      setError('#job-action-error', (what === 'cancel' ? 'Cancel' : 'Resubmit') + ' refused: ' + e.message);
    }
  };
  $('#job-cancel').onclick = () => act('cancel');
  $('#job-resubmit').onclick = () => act('resubmit');
  await poll(token, refresh);
}

// ---------- comparison

async function viewCompare(token, ids) {
  show('view-compare');
  setError('#compare-error', '');
  destroyCharts();
  const sets = ids.map((id, k) => ({ label: 'job ' + id, color: COLORS[k % COLORS.length] }));
  lineChart('cmp-w', 'mean w [%]', sets);
  lineChart('cmp-cracks', 'micro-cracks', sets);
  lineChart('cmp-blocks', 'blocks', sets.map((s) => ({ ...s, stepped: true })));
  lineChart('cmp-cif', 'CIF', sets);
  const refresh = async () => {
    let all;
    try {
      all = await Promise.all(ids.map((id) => api('/api/v1/jobs/' + id + '?max_points=2000')));
    } catch (e) {
      if (token !== viewToken) return;
      setError('#compare-error', 'Cannot compare: ' + e.message);
      stopPolling();
      return;
    }
    if (token !== viewToken) return;
    const label = (j) => 'job ' + j.id + (j.name && j.name !== j.preset ? ' ' + j.name : '') + ' (' + (j.preset || j.scene) + ')';
    for (const id of ['cmp-w', 'cmp-cracks', 'cmp-blocks', 'cmp-cif'])
      charts[id].data.datasets.forEach((ds, k) => { ds.label = label(all[k].job); });
    const per = (f) => all.map((d) => d.series.map((s) => ({ x: s.time_h, y: f(s) })));
    setPoints('cmp-w', per((s) => s.w_mean_pct));
    setPoints('cmp-cracks', per((s) => s.microcracks_soil_soil + s.microcracks_soil_boundary));
    setPoints('cmp-blocks', per((s) => s.blocks));
    setPoints('cmp-cif', per((s) => s.crack_intensity));
    const rows = [['job', (d) => el('a', { href: '#/job/' + d.job.id, text: d.job.id })],
      ['owner', (d) => d.job.owner], ['preset', (d) => d.job.preset || d.job.scene], ['state', (d) => stateBadge(d.job.state)],
      ['time [h]', (d) => fmt(d.job.progress.time_h)], ['mean w [%]', (d) => fmt(d.job.progress.w_mean_pct)],
      ['micro-cracks soil–soil', (d) => d.cracks.soil_soil], ['micro-cracks soil–boundary', (d) => d.cracks.soil_boundary],
      ['tensile / shear / mixed', (d) => d.cracks.tensile + ' / ' + d.cracks.shear + ' / ' + d.cracks.mixed],
      ['first macro-crack', (d) => d.crack_history.first_macro_crack ? fmt(d.crack_history.first_macro_crack.time_h) + ' h, w ' + fmt(d.crack_history.first_macro_crack.w_mean_pct) + ' %' : '—'],
      ['blocks (max)', (d) => d.crack_history.max_blocks], ['crack intensity factor', (d) => fmt(d.job.progress.crack_intensity, 4)]];
    $('#compare-table').replaceChildren(...rows.map(([k, f]) => el('tr', {}, el('th', { text: k }),
      ...all.map((d) => { const v = f(d); return el('td', {}, v instanceof Node ? v : String(v)); }))));
    if (all.every((d) => FINAL.has(d.job.state))) stopPolling();
  };
  await poll(token, refresh);
}

// ---------- studies

// the figures of a study's results table (study_results.cpp) as the page names them
const METRIC_LABELS = {
  time_h: 'final time [h]', w_mean_pct: 'final mean w [%]', blocks: 'blocks at the end', cif: 'crack intensity factor',
  microcracks_soil_soil: 'micro-cracks soil–soil', microcracks_soil_boundary: 'micro-cracks soil–boundary',
  first_crack_time_h: 'first micro-crack: time [h]', first_crack_w_mean_pct: 'first micro-crack: w [%]',
  first_macro_crack_time_h: 'first macro-crack: time [h]', first_macro_crack_w_mean_pct: 'first macro-crack: w [%]',
  particles: 'particles', mechanical_steps: 'DEM steps', wall_s: 'engine wall time [s]',
};

// proto JSON writes int64 and NaN as strings, and states by their enum names (JOB_STATE_RUNNING)
const num = (v) => (v === null || v === undefined || v === '' ? NaN : Number(v));
const shortState = (s) => String(s).replace(/^JOB_STATE_/, '');

// a study (or a results response's rows) with the states named as the jobs' JSON names them
function normalStudy(s) {
  s.state = shortState(s.state);
  for (const c of s.children || []) {
    c.job.state = shortState(c.job.state);
    c.job.progress = c.job.progress || {};  // unset until the child's first sample
  }
  return s;
}

function childrenDone(s) {
  return s.children_succeeded + s.children_failed + s.children_cancelled;
}

function bestObjective(s) {
  const c = s.calibration;
  return s.kind === 'calibration' && c && c.best_evaluation >= 0 ? fmt(num(c.best_objective), 4) + ' (e' + c.best_evaluation + ')' : '';
}

function countBar(done, total) {
  const bar = el('span', { class: 'bar' }, el('span'));
  bar.firstChild.style.width = (total ? Math.round((100 * done) / total) : 0) + '%';
  return bar;
}

async function viewStudies(token) {
  show('view-studies');
  const refresh = async () => {
    let body;
    try {
      body = await api('/api/v1/studies?all=1&page_size=200');
      setError('#studies-error', '');
    } catch (e) {
      setError('#studies-error', 'Cannot list the studies: ' + e.message);
      return;
    }
    if (token !== viewToken) return;
    $('#studies-table tbody').replaceChildren(...body.studies.map(normalStudy).map((s) => {
      const done = childrenDone(s);
      return el('tr', { 'data-study-id': s.id, 'data-state': s.state },
        el('td', {}, el('a', { href: '#/study/' + s.id, text: s.id })),
        el('td', { text: s.name }),
        el('td', { text: s.kind }),
        el('td', { text: s.owner }),
        el('td', {}, stateBadge(s.state)),
        el('td', {}, countBar(done, s.children_total), done + ' of ' + s.children_total),
        ...[s.children_succeeded, s.children_running, s.children_queued, s.children_failed, s.children_cancelled]
          .map((n) => el('td', { class: 'num', text: String(n) })),
        el('td', { class: 'num', text: bestObjective(s) }),
        el('td', { text: when(num(s.submit_time_ms)) }));
    }));
    $('#studies-empty').hidden = body.studies.length > 0;
    $('#studies-count').textContent = body.studies.length + (body.studies.length === 1 ? ' study' : ' studies') +
      (me && me.admin ? ' (all users)' : '');
  };
  await poll(token, refresh);
}

function studyPlan(s) {
  try { return JSON.parse(s.plan_json || '{}'); } catch (e) { return {}; }
}

function studyFacts(s, plan) {
  const parts = ['owner ' + s.owner, s.kind];
  if (s.kind === 'ensemble') parts.push(plan.members + ' packing seeds' + (plan.first_seed !== undefined ? ' from ' + plan.first_seed : ''));
  if (s.kind === 'sweep') parts.push((plan.axes || []).map((a) => a.field + ' ∈ {' + a.values.join(', ') + '}').join(' × '));
  if (s.kind === 'calibration' && s.calibration) {
    const c = s.calibration;
    parts.push(c.evaluations + ' of at most ' + c.max_evaluations + ' evaluations');
    if (c.best_evaluation >= 0) parts.push('best objective ' + fmt(num(c.best_objective), 4) + ' (e' + c.best_evaluation + ')');
    if (c.finished) parts.push(c.error ? 'failed: ' + c.error : 'stopped: ' + c.stop_reason);
  }
  parts.push(childrenDone(s) + ' of ' + s.children_total + ' children done: ' + s.children_succeeded + ' succeeded, ' +
    s.children_running + ' running, ' + s.children_queued + ' queued, ' + s.children_failed + ' failed, ' +
    s.children_cancelled + ' cancelled');
  if (s.cancel_requested) parts.push('cancel requested');
  parts.push('submitted ' + when(num(s.submit_time_ms)));
  return parts.join(' · ');
}

// where a child sits on the plot's x axis: its seed (an ensemble), its value (a sweep of one numeric
// field), else its index
function childAxis(s, plan, children) {
  if (s.kind === 'ensemble' && children.every((c) => /^seed=\d+$/.test(c.label)))
    return { title: 'packing seed', x: (c) => Number(c.label.slice(5)) };
  const axes = plan.axes || [];
  if (s.kind === 'sweep' && axes.length === 1 && axes[0].values.every((v) => Number.isFinite(Number(v))))
    return { title: axes[0].field, x: (c) => Number(axes[0].values[c.index]) };
  return { title: 'child #', x: (c) => c.index };
}

// the x range of a plot over these x values: half a step of margin around whole numbers (seeds,
// indices, evaluations), 5 % around others
function xRange(xs) {
  if (!xs.length) return [0, 1];
  const lo = Math.min(...xs), hi = Math.max(...xs);
  const margin = xs.every((x) => Number.isInteger(x)) ? 0.5 : 0.05 * (hi - lo || 1);
  return [lo - margin, hi + margin];
}

// sets the plot's x range to xRange(xs), with a tick at each whole x (none between)
function fitXAxis(id, xs) {
  const x = charts[id].options.scales.x;
  [x.min, x.max] = xRange(xs);
  const whole = xs.length > 0 && xs.every((v) => Number.isInteger(v));
  x.afterBuildTicks = whole ? (scale) => { scale.ticks = [...new Set(xs)].sort((a, b) => a - b).map((value) => ({ value })); } : undefined;
}

// a CSV of numbers and simple text (calibration.csv) as an array of objects by header
function parseCsv(text) {
  const rows = [];
  for (const line of text.split('\n')) {
    if (!line) continue;
    const cells = [];
    let cur = '', quoted = false;
    for (let i = 0; i < line.length; i++) {
      const ch = line[i];
      if (quoted) {
        if (ch === '"' && line[i + 1] === '"') { cur += '"'; i++; } else if (ch === '"') quoted = false; else cur += ch;
      } else if (ch === '"') quoted = true;
      else if (ch === ',') { cells.push(cur); cur = ''; } else cur += ch;
    }
    cells.push(cur);
    rows.push(cells);
  }
  const head = rows.shift() || [];
  return rows.map((r) => Object.fromEntries(head.map((h, k) => [h, r[k]])));
}

function aggregateRows(res, plotted) {
  const head = el('tr', {}, ...['metric', 'n', 'mean', 'spread (sd)', 'min', 'max'].map((h) => el('th', { text: h })));
  const counts = new Set(['blocks', 'microcracks_soil_soil', 'microcracks_soil_boundary', 'particles', 'mechanical_steps']);
  const rows = res.stats.map((st) => {
    const n = st.n, d = st.metric.endsWith('_pct') || st.metric.endsWith('_h') ? 2 : st.metric === 'cif' ? 4 : 1;
    const v = (x, whole) => (n > 0 ? fmt(num(x), whole && counts.has(st.metric) ? 0 : d) : '—');
    return el('tr', { 'data-metric': st.metric, class: st.metric === plotted ? 'plotted' : '' },
      el('th', { text: METRIC_LABELS[st.metric] || st.metric }), el('td', { class: 'num', text: String(n) }),
      el('td', { class: 'num' + (st.metric === plotted ? ' best' : ''), text: v(st.mean) }),
      el('td', { class: 'num', text: n > 1 ? '± ' + fmt(num(st.stddev), d) : '—' }),
      el('td', { class: 'num', text: v(st.min, true) }), el('td', { class: 'num', text: v(st.max, true) }));
  });
  return [el('thead', {}, head), el('tbody', {}, ...rows)];
}

function fitRows(fit) {
  const p = fit.progress || {};
  const out = [el('tr', {}, el('th', { text: 'best objective' }),
    el('td', { class: 'num best', colspan: '6', text: p.best_evaluation >= 0 ? fmt(num(p.best_objective), 4) + ' at evaluation e' + p.best_evaluation : 'no evaluation yet' }))];
  for (const q of fit.parameters || [])
    out.push(el('tr', { 'data-parameter': q.name }, el('th', { text: q.name }), el('td', { class: 'num', colspan: '6', text: fmt(num(q.value), 5) })));
  if ((fit.targets || []).length) {
    out.push(el('tr', {}, ...['target', 'value', 'tolerance', 'mean', 'sd', 'missing', 'residual'].map((h) => el('th', { text: h }))));
    for (const t of fit.targets)
      out.push(el('tr', { 'data-target': t.name }, el('th', { text: t.name }),
        ...[fmt(num(t.value), 3), fmt(num(t.tolerance), 3), fmt(num(t.mean), 3), fmt(num(t.sd), 3), String(t.missing), fmt(num(t.residual), 3)]
          .map((v) => el('td', { class: 'num', text: v }))));
  }
  return out;
}

function childRow(c, row, metrics) {
  const j = c.job, p = j.progress;
  const value = (m) => (row && row.has_summary ? num(row.values[metrics.indexOf(m)]) : NaN);
  const summary = row && row.has_summary;
  const cracks = summary ? value('microcracks_soil_soil') + value('microcracks_soil_boundary')
    : num(p.microcracks_soil_soil) + num(p.microcracks_soil_boundary);
  return el('tr', { 'data-child': String(c.index), 'data-job-id': j.id, 'data-state': j.state },
    el('td', { class: 'num', text: String(c.index) }),
    el('td', {}, el('a', { href: '#/job/' + j.id, text: j.id })),
    el('td', { text: c.label }),
    el('td', {}, stateBadge(j.state)),
    progressCell(j),
    el('td', { class: 'num', text: fmt(summary ? value('time_h') : p.time_h) }),
    el('td', { class: 'num', text: fmt(summary ? value('w_mean_pct') : p.w_mean_pct, 1) }),
    el('td', { class: 'num', text: Number.isNaN(cracks) ? '—' : String(cracks) }),
    el('td', { class: 'num', text: fmt(summary ? value('blocks') : num(p.blocks), 0) }),
    el('td', { class: 'num', text: fmt(summary ? value('cif') : p.crack_intensity, 4) }),
    el('td', { class: 'num', 'data-metric': 'first_macro_crack_w_mean_pct', text: fmt(value('first_macro_crack_w_mean_pct'), 1) }),
    el('td', { class: 'num', text: fmt(summary ? value('wall_s') : p.wall_s, 1) }));
}

async function viewStudy(token, id) {
  show('view-study');
  setError('#study-error', '');
  setError('#study-action-error', '');
  $('#study-body').hidden = true;
  destroyCharts();
  let study = null, res = null, evaluations = [], chosen = '', picked = false, done = false, drawnKind = '';
  const select = $('#study-metric');
  select.replaceChildren();
  for (const t of ['#study-aggregate', '#study-fit', '#study-children tbody']) $(t).replaceChildren();

  // the plot: a calibration's objective per evaluation, else the chosen metric per child with the mean
  const draw = () => {
    const plan = studyPlan(study);
    if (study.kind === 'calibration') {
      const objective = evaluations.map((e) => ({ x: num(e.evaluation), y: num(e.objective) })).filter((q) => Number.isFinite(q.y));
      let best = Infinity;
      const bestSoFar = objective.map((q) => ({ x: q.x, y: (best = Math.min(best, q.y)) }));
      const ys = objective.map((q) => q.y);
      const log = ys.length > 1 && Math.min(...ys) > 0 && Math.max(...ys) / Math.min(...ys) > 100;
      if (drawnKind !== 'calibration' + log) {
        lineChart('study-plot', 'objective', [{ label: 'objective of each evaluation', points: true }, { label: 'best so far', stepped: true }],
          null, 'evaluation', log ? 'logarithmic' : 'linear');
        drawnKind = 'calibration' + log;
      }
      fitXAxis('study-plot', objective.map((q) => q.x));
      setPoints('study-plot', [objective, bestSoFar]);
      return;
    }
    const metric = chosen;
    const k = res.metrics.indexOf(metric);
    const axis = childAxis(study, plan, study.children);
    const byIndex = new Map(res.rows.map((r) => [r.index, r]));
    const pts = [];
    for (const c of study.children) {
      const r = byIndex.get(c.index);
      const y = r && r.has_summary && r.state === 'SUCCEEDED' ? num(r.values[k]) : NaN;
      if (Number.isFinite(y)) pts.push({ x: axis.x(c), y });
    }
    pts.sort((a, b) => a.x - b.x);
    const st = res.stats.find((q) => q.metric === metric) || { n: 0 };
    const xs = study.children.map((c) => axis.x(c));
    const span = xRange(xs);
    const flat = (v) => (st.n > 0 ? span.map((x) => ({ x, y: v })) : []);
    const key = study.kind + metric + axis.title;
    if (drawnKind !== key) {
      lineChart('study-plot', METRIC_LABELS[metric] || metric, [
        { label: 'each child', points: study.kind === 'ensemble', markers: true },
        { label: 'mean', dash: [6, 3], color: '#555' },
        { label: 'mean ± sd', dash: [2, 3], color: '#999' },
        { label: '', dash: [2, 3], color: '#999' }], null, axis.title);
      charts['study-plot'].options.plugins.legend.labels.filter = (item) => item.text !== '';
      drawnKind = key;
    }
    fitXAxis('study-plot', xs);
    const sd = st.n > 1 ? num(st.stddev) : NaN;
    setPoints('study-plot', [pts, flat(num(st.mean)), Number.isFinite(sd) ? flat(num(st.mean) + sd) : [],
      Number.isFinite(sd) ? flat(num(st.mean) - sd) : []]);
    $('#study-aggregate').replaceChildren(...aggregateRows(res, metric));
  };
  select.onchange = () => { chosen = select.value; picked = true; if (study && res) draw(); };

  const refresh = async () => {
    let d, r;
    try {
      d = await api('/api/v1/studies/' + id);
    } catch (e) {
      if (token !== viewToken) return;
      $('#study-body').hidden = true;
      setError('#study-error', e.status === 404 ? 'Study ' + id + ' not found (' + e.message + ').' : e.status === 400 ? e.message : 'Cannot load study ' + id + ': ' + e.message);
      stopPolling();
      return;
    }
    try {
      r = await api('/api/v1/studies/' + id + '/results');
      if (d.study.kind === 'calibration') {
        try {
          evaluations = parseCsv(await api('/api/v1/studies/' + id + '/files/calibration.csv', { asText: true }));
        } catch (e) {
          if (e.status !== 404) throw e;  // 404: no evaluation logged yet
          evaluations = [];
        }
      }
    } catch (e) {
      if (token === viewToken) setError('#study-action-error', e.message);
      return;
    }
    if (token !== viewToken) return;
    study = normalStudy(d.study);
    res = r;
    for (const q of res.rows) q.state = shortState(q.state);
    $('#study-body').hidden = false;
    $('#study-title').textContent = 'Study ' + study.id + (study.name ? ' — ' + study.name : '');
    const badge = $('#study-state');
    badge.className = 'state ' + study.state;
    badge.textContent = study.state;
    const plan = studyPlan(study);
    $('#study-facts').textContent = studyFacts(study, plan);
    $('#study-progress-bar').style.width = (study.children_total ? Math.round((100 * childrenDone(study)) / study.children_total) : 0) + '%';
    $('#study-cancel').hidden = !(me && me.user === study.owner) || FINAL.has(study.state) || study.cancel_requested;
    const calibration = study.kind === 'calibration';
    select.hidden = calibration;
    $('#study-aggregate').hidden = calibration;
    $('#study-fit').hidden = !calibration;
    $('#study-aggregate-title').textContent = calibration ? 'Fit' : study.kind === 'ensemble' ? 'Aggregate over the seeds' : 'Aggregate over the sweep';
    $('#study-plot-title').textContent = calibration ? 'Objective per evaluation' : study.kind === 'ensemble' ? 'Per packing seed' : 'Across the sweep';
    if (calibration) {
      $('#study-fit').replaceChildren(...fitRows(r.fit || {}));
    } else {
      const haveMacro = r.rows.some((q) => q.has_summary && Number.isFinite(num(q.values[r.metrics.indexOf('first_macro_crack_w_mean_pct')])));
      if (!picked) chosen = haveMacro ? 'first_macro_crack_w_mean_pct' : 'w_mean_pct';  // until one is picked
      if (select.options.length !== r.metrics.length)
        select.replaceChildren(...r.metrics.map((m) => el('option', { value: m, text: METRIC_LABELS[m] || m })));
      select.value = chosen;
    }
    draw();
    const byIndex = new Map(r.rows.map((q) => [q.index, q]));
    $('#study-children tbody').replaceChildren(...study.children.map((c) => childRow(c, byIndex.get(c.index), r.metrics)));
    if (FINAL.has(study.state)) {
      if (done) stopPolling();  // one more pass after the final state picks up the last summaries
      done = true;
    }
  };
  $('#study-cancel').onclick = async () => {
    setError('#study-action-error', '');
    if (!confirm('Cancel study ' + id + ' and every child that has not ended?')) return;
    try {
      await api('/api/v1/studies/' + id + '/cancel', { method: 'POST' });  // shown at the next poll
    } catch (e) {
      setError('#study-action-error', 'Cancel refused: ' + e.message);
    }
  };
  $('#study-csv').onclick = async () => {
    try {
      const url = URL.createObjectURL(await api('/api/v1/studies/' + id + '/results.csv', { asBlob: true }));
      const link = el('a', { href: url, download: 'study-' + id + '.csv' });
      document.body.append(link);
      link.click();
      link.remove();
      setTimeout(() => URL.revokeObjectURL(url), 10000);
    } catch (e) {
      setError('#study-action-error', 'Download of the CSV failed: ' + e.message);
    }
  };
  await poll(token, refresh);
}

// ---------- routing

// runs refresh now and then every POLL_MS until stopPolling() (or the next view); a tick that comes
// while the last refresh is still waiting for the daemon is skipped (no two refreshes of a view overlap)
async function poll(token, refresh) {
  polling = true;
  let busy = false;
  const once = async () => {
    if (busy) return;
    busy = true;
    try { await refresh(); } finally { busy = false; }
  };
  await once();
  if (polling && token === viewToken) timer = setInterval(once, POLL_MS);
}

function stopPolling() {
  polling = false;
  clearInterval(timer);
  timer = null;
}

async function route() {
  stopPolling();
  const token = ++viewToken;
  const hash = location.hash || '#/jobs';
  if (!sessionStorage.getItem(TOKEN_KEY)) return viewSignin();
  if (!me) {
    try {
      me = await api('/api/v1/whoami');
    } catch (e) {
      if (e.status === 401) { signOut('The server refused the token (' + e.message + '); sign in again.'); return; }
      setError('#jobs-error', e.message);
    }
  }
  if (token !== viewToken) return;
  $('#nav').hidden = false;
  $('#whoami').textContent = me ? 'signed in as ' + me.user + (me.admin ? ' (admin)' : '') : '';
  let m;
  if ((m = /^#\/job\/([^/]+)$/.exec(hash))) return viewJob(token, decodeURIComponent(m[1]));
  if ((m = /^#\/study\/([^/]+)$/.exec(hash))) return viewStudy(token, decodeURIComponent(m[1]));
  if (hash === '#/studies') return viewStudies(token);
  if ((m = /^#\/compare\/(.+)$/.exec(hash))) {
    const ids = decodeURIComponent(m[1]).split(',').filter((s) => s);
    if (ids.length < 1) { location.hash = '#/jobs'; return; }
    return viewCompare(token, ids);
  }
  if (hash === '#/signin') { location.hash = '#/jobs'; return; }
  return viewJobs(token);
}

window.addEventListener('hashchange', route);
window.addEventListener('DOMContentLoaded', () => {
  $('#signin-form').addEventListener('submit', signIn);
  $('#signout').addEventListener('click', () => signOut(''));
  route();
});
