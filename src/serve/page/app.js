// The gridlore playground: live diagnostics while the rules are edited, maps picked or
// uploaded, solving, and the explanation of the cell under the mouse. Everything comes from
// the server that served this page; nothing is loaded from anywhere else.
'use strict';

const $ = (id) => document.getElementById(id);
const el = (tag, attrs = {}, ...children) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v; else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
};

const page = {
  state: null,       // GET /api/state
  maps: new Map(),   // id -> map description
  map: null,         // the map shown
  solve: null,       // the latest solve's answer
  lastExample: null, // the text of the example program last loaded, to tell if it was edited
  checkSeq: 0,
  pinned: null,      // [x, y] of a pinned cell
  explained: new Map(),
  hoverSeq: 0,
};

function setStatus(text, state) {
  $('status').textContent = text;
  if (state) document.body.dataset.state = state;
}

async function request(method, url, body, type = 'application/json') {
  const options = { method, headers: {} };
  if (body !== undefined) {
    options.body = body;
    options.headers['Content-Type'] = type;
  }
  let response;
  try {
    response = await fetch(url, options);
  } catch (e) {
    throw { error: `the playground's server does not answer (${e.message}); is \`gridlore serve\` still running?` };
  }
  let data;
  try {
    data = await response.json();
  } catch (e) {
    throw { error: `the server's answer is not JSON (HTTP ${response.status})` };
  }
  if (!response.ok) throw data;
  return data;
}

function showError(e) {
  const box = $('error');
  box.replaceChildren();
  if (!e) { box.hidden = true; return; }
  box.append(e.error || String(e));
  if (e.help) box.append(el('span', { class: 'help' }, e.help));
  box.hidden = false;
}

// ---- the editor: line numbers, live diagnostics -----------------------------------------

function drawGutter(marks = new Map()) {
  const lines = $('rules').value.split('\n').length;
  const gutter = $('gutter');
  const spans = [];
  for (let i = 1; i <= lines; i++) {
    const span = el('span', marks.has(i) ? { class: marks.get(i) } : {}, String(i));
    spans.push(span);
  }
  gutter.replaceChildren(...spans);
  gutter.scrollTop = $('rules').scrollTop;
}

function showDiagnostics(report) {
  const list = $('diagnostics');
  list.replaceChildren();
  const marks = new Map();
  for (const d of report.diagnostics) {
    const where = d.line ? `line ${d.line}:${d.column}` : 'program';
    const item = el('li', { class: d.severity, 'data-line': d.line || '' },
      el('span', { class: 'where' }, where),
      el('span', { class: 'message' }, d.message),
      el('span', { class: 'code' }, d.code));
    if (d.help) item.append(el('span', { class: 'help' }, d.help));
    if (d.line) {
      for (let l = d.line; l <= (d.end_line || d.line); l++) {
        if (marks.get(l) !== 'err') marks.set(l, d.severity === 'error' ? 'err' : 'warn');
      }
      item.addEventListener('click', () => goToLine(d.line, d.column));
    }
    list.append(item);
  }
  drawGutter(marks);
  const chip = $('check-state');
  if (report.errors > 0) {
    chip.textContent = `${report.errors} error${report.errors === 1 ? '' : 's'}`;
    chip.className = 'chip err';
  } else {
    chip.textContent = report.warnings > 0 ? `no errors, ${report.warnings} warning${report.warnings === 1 ? '' : 's'}` : 'no errors';
    chip.className = 'chip ok';
  }
  $('solve').disabled = report.errors > 0 || !page.map;
  document.body.dataset.errors = String(report.errors);
}

function goToLine(line, column) {
  const area = $('rules');
  const lines = area.value.split('\n');
  let offset = 0;
  for (let i = 0; i < line - 1 && i < lines.length; i++) offset += lines[i].length + 1;
  offset += Math.max(0, (column || 1) - 1);
  area.focus();
  area.setSelectionRange(offset, offset);
}

let checkTimer = null;
function scheduleCheck() {
  clearTimeout(checkTimer);
  $('check-state').textContent = 'checking…';
  $('check-state').className = 'chip';
  document.body.dataset.errors = '';
  checkTimer = setTimeout(check, 250);
}

async function check() {
  const seq = ++page.checkSeq;
  try {
    const report = await request('POST', '/api/check', JSON.stringify({ rules: $('rules').value }));
    if (seq === page.checkSeq) showDiagnostics(report);
  } catch (e) {
    if (seq === page.checkSeq) showError(e);
  }
}

function loadRules(text) {
  $('rules').value = text;
  $('rules').scrollTop = 0;
  page.lastExample = text;
  drawGutter();
  check();
}

// ---- maps ----------------------------------------------------------------------------

function describe(m) {
  return `${m.width} × ${m.height} cells, ${m.uncertain} uncertain${m.masses ? ', masses' : ''}`;
}

function addMapOption(m, selected) {
  page.maps.set(m.id, m);
  const option = el('option', { value: m.id }, m.name);
  $('map').append(option);
  if (selected) $('map').value = m.id;
}

// Pixels per cell side: a whole number where there is room, so that cells are crisp squares;
// a big map gets 1.5 or 1 (the pictures are drawn pixelated, never blurred).
function scaleFor(m) {
  const room = Math.max(200, Math.min(560, ($('pictures').clientWidth - 20) / 2));
  const fit = room / Math.max(m.width, m.height);
  if (fit >= 2) return Math.min(40, Math.floor(fit));
  return fit >= 1.5 ? 1.5 : 1;
}

function sizePicture(img, m) {
  const s = scaleFor(m);
  img.style.width = `${m.width * s}px`;
  img.style.height = `${m.height * s}px`;
  img.dataset.width = m.width;
  img.dataset.height = m.height;
}

function selectMap(id, { solveNow = true } = {}) {
  const m = page.maps.get(id);
  if (!m) return;
  page.map = m;
  $('map').value = id;
  $('map-info').textContent = describe(m);
  const fused = $('fused');
  sizePicture(fused, m);
  fused.src = m.picture;
  const derived = $('derived');
  derived.removeAttribute('src');
  delete derived.dataset.solve;
  sizePicture(derived, m);
  page.solve = null;
  page.pinned = null;
  clearResults();
  // A map that comes with a program of its own gets it, unless the editor holds edits.
  if (m.rules !== null && m.rules !== undefined && $('rules').value === page.lastExample) {
    $('rules-example').value = String(m.rules);
    loadRules(page.state.rules[m.rules].text);
  }
  if (solveNow) solve();
}

async function upload(file) {
  setStatus(`reading ${file.name}…`, 'uploading');
  try {
    const bytes = await file.arrayBuffer();
    const m = await request('POST', `/api/maps?name=${encodeURIComponent(file.name)}`, bytes, 'application/octet-stream');
    showError(null);
    addMapOption(m, true);
    selectMap(m.id);
  } catch (e) {
    showError(e);
    setStatus(`${file.name} was not read`, 'error');
  } finally {
    $('upload').value = '';
  }
}

// ---- solving -------------------------------------------------------------------------

function clearResults() {
  $('per-rule').tBodies[0].replaceChildren();
  $('summary').textContent = '';
  $('derived-note').textContent = '';
  $('explanation').textContent = '';
  delete $('explanation').dataset.cell;
  $('cell-name').textContent = '— hover a map (click pins a cell)';
  page.explained.clear();
  for (const m of document.querySelectorAll('.marker')) m.hidden = true;
}

async function solve() {
  if (!page.map) return;
  const started = performance.now();
  $('solve').disabled = true;
  setStatus(`solving ${page.map.name}…`, 'solving');
  try {
    const s = await request('POST', '/api/solve', JSON.stringify({ map: page.map.id, rules: $('rules').value }));
    if (s.map.id !== page.map.id) return;
    showError(null);
    page.solve = s;
    page.explained.clear();
    showSolve(s);
    const seconds = ((performance.now() - started) / 1000).toFixed(2);
    setStatus(`solved ${s.map.name} in ${seconds} s`, 'solved');
  } catch (e) {
    showError(e);
    if (e.diagnostics) showDiagnostics(e.diagnostics);
    setStatus('the solve failed', 'error');
  } finally {
    $('solve').disabled = document.body.dataset.errors !== '0' && document.body.dataset.errors !== '';
  }
}

function showSolve(s) {
  const derived = $('derived');
  derived.onload = () => { derived.dataset.solve = String(s.id); };
  delete derived.dataset.solve;
  derived.src = s.picture;
  const sum = s.summary;
  const body = $('per-rule').tBodies[0];
  body.replaceChildren();
  for (const r of sum.per_rule) {
    body.append(el('tr', {}, el('td', {}, r.rule), el('td', {}, String(r.instances)), el('td', {}, String(r.satisfied)),
      el('td', {}, String(r.falsified)), el('td', {}, String(r.falsified_weight))));
  }
  const verdict = sum.optimal ? 'optimal' : `not proven optimal (lower bound ${sum.lower_bound})`;
  const secs = sum.seconds;
  $('summary').textContent = `falsified weight ${sum.falsified_weight} (${verdict}), satisfied ${sum.satisfied_weight}; ` +
    `${sum.instances} instances, ${sum.variables} variables, ${sum.components} components; ` +
    `ground ${secs.ground.toFixed(3)} s, lower ${secs.lower.toFixed(3)} s, solve ${secs.solve.toFixed(3)} s`;
  $('derived-note').textContent = `— ${sum.changed_cells} cells changed`;
  if (page.pinned) explainCell(...page.pinned);
}

// ---- explanations --------------------------------------------------------------------

function cellAt(img, event) {
  const rect = img.getBoundingClientRect();
  const w = Number(img.dataset.width), h = Number(img.dataset.height);
  const cx = Math.floor(((event.clientX - rect.left) / rect.width) * w);
  const row = Math.floor(((event.clientY - rect.top) / rect.height) * h);
  if (cx < 0 || row < 0 || cx >= w || row >= h) return null;
  // The top row of a picture is y = h − 1: (0,0) is the bottom-left cell.
  return [cx, h - 1 - row];
}

function placeMarkers(x, y, pinned) {
  if (!page.map) return;
  const { width: w, height: h } = page.map;
  for (const img of [$('fused'), $('derived')]) {
    const marker = img.nextElementSibling;
    const cw = img.clientWidth / w, ch = img.clientHeight / h;
    marker.style.left = `${x * cw}px`;
    marker.style.top = `${(h - 1 - y) * ch}px`;
    marker.style.width = `${cw}px`;
    marker.style.height = `${ch}px`;
    marker.classList.toggle('pinned', pinned);
    marker.hidden = false;
  }
}

async function explainCell(x, y) {
  const s = page.solve;
  if (!s) return;
  const key = `${s.id}:${x},${y}`;
  const seq = ++page.hoverSeq;
  $('cell-name').textContent = `(${x},${y})${page.pinned ? ' — pinned, click again to unpin' : ''}`;
  let text = page.explained.get(key);
  if (text === undefined) {
    try {
      const answer = await request('GET', `/api/solves/${s.id}/explain?x=${x}&y=${y}`);
      text = answer.text;
      page.explained.set(key, text);
    } catch (e) {
      text = `(no explanation: ${e.error || e})`;
    }
  }
  if (seq !== page.hoverSeq || page.solve !== s) return;
  const pre = $('explanation');
  pre.textContent = text;
  pre.dataset.cell = `${x},${y}`;
}

let hoverTimer = null;
function onHover(event) {
  if (page.pinned || !page.map) return;
  const cell = cellAt(event.currentTarget, event);
  if (!cell) return;
  placeMarkers(cell[0], cell[1], false);
  clearTimeout(hoverTimer);
  hoverTimer = setTimeout(() => explainCell(cell[0], cell[1]), 60);
}

function onClick(event) {
  const cell = cellAt(event.currentTarget, event);
  if (!cell) return;
  const same = page.pinned && page.pinned[0] === cell[0] && page.pinned[1] === cell[1];
  page.pinned = same ? null : cell;
  placeMarkers(cell[0], cell[1], !same);
  explainCell(cell[0], cell[1]);
}

// ---- start ---------------------------------------------------------------------------

async function start() {
  const area = $('rules');
  area.addEventListener('input', () => { drawGutter(); scheduleCheck(); });
  area.addEventListener('scroll', () => { $('gutter').scrollTop = area.scrollTop; });
  area.addEventListener('keydown', (e) => {
    if (e.key === 'Tab' && !e.shiftKey) {
      e.preventDefault();
      area.setRangeText('  ', area.selectionStart, area.selectionEnd, 'end');
      drawGutter();
      scheduleCheck();
    } else if (e.key === 'Enter' && (e.ctrlKey || e.metaKey)) {
      e.preventDefault();
      if (!$('solve').disabled) solve();
    }
  });
  $('solve').addEventListener('click', solve);
  $('map').addEventListener('change', (e) => selectMap(e.target.value));
  $('upload').addEventListener('change', (e) => { if (e.target.files[0]) upload(e.target.files[0]); });
  $('rules-example').addEventListener('change', (e) => loadRules(page.state.rules[Number(e.target.value)].text));
  for (const img of [$('fused'), $('derived')]) {
    img.addEventListener('mousemove', onHover);
    img.addEventListener('click', onClick);
  }
  try {
    page.state = await request('GET', '/api/state');
  } catch (e) {
    showError(e);
    setStatus('the playground did not start', 'error');
    return;
  }
  const st = page.state;
  st.rules.forEach((r, i) => $('rules-example').append(el('option', { value: String(i) }, r.name)));
  for (const entry of st.legend) {
    $('legend').append(el('li', {}, el('i', { style: `background:${entry.colour}` }), entry.label));
  }
  for (const m of st.maps) addMapOption(m, m.id === st.first_map);
  const first = page.maps.get(st.first_map);
  const program = first && first.rules !== null ? first.rules : 0;
  $('rules-example').value = String(program);
  loadRules(st.rules[program].text);
  selectMap(st.first_map);
}

start();
