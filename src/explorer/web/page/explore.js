// The relief explorer page (docs/explore.md): sliders and number fields for each gear's relief and
// the torque, the evaluator (GearOpt's models/ compiled to WebAssembly, src/explorer) behind them,
// uPlot charts. Every number shown comes from the evaluator; this script only moves values between
// the controls, the evaluator and the charts, and scales SI arrays by the evaluator's unit factors.
'use strict';

(function () {
  const data = JSON.parse(document.getElementById('gearopt-data').textContent);
  const $ = (id) => document.getElementById(id);
  const state = {
    ready: false,
    errors: [],
    generation: 0,        // bumped by every change: a survey under way for an older design stops
    restTimer: null,
    pinned: null,         // {title, steX, ste, harris, survey}
    survey: [],
    lastStatic: null,
    staticMs: null,
    staticCount: 0,       // static redraws so far
    staticTiming: null,   // the last one's {total, evaluation, charts}, ms
    harrisMs: null,       // a sliced model's Harris map, drawn after the static redraw
    harrisCount: 0,
    dynamicMs: null,
    surveyCount: 0,       // surveys completed so far
    surveyLog: [],        // each completed survey's {refined, ms, speeds}
  };
  window.gearoptExplorer = state;

  function status(text, isError) {
    const s = $('status');
    s.textContent = text;
    s.className = isError ? 'error' : '';
  }

  function fail(text) {
    state.errors.push(text);
    status(text, true);
  }

  function bytesOfBase64(text) {
    const binary = atob(text.trim());
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
    return bytes;
  }

  // --- Controls -----------------------------------------------------------------------------

  const GEARS = ['pinion', 'gear'];
  const SHAPES = ['none', 'linear', 'parabolic1', 'parabolic2'];
  const START_LABELS = {
    start_roll_deg: 'start roll angle',
    start_diameter: 'start diameter d_Ca',
    start_percent: 'start, % of the profile from the tip',
    start_length: 'start length L_Ca from the tip',
  };

  let G = null, ex = null, units = null, geometry = null;  // G: the WebAssembly module
  // 'spur' (one mesh), 'face' (a helical or lead-modified face as thin slices) or 'bevel' (its
  // Tredgold slices): what the evaluator solves and so which charts the page draws.
  let kind = 'spur';
  const gears = [];  // per gear: its value {shape, startKey, start, amount, rootStart, rootAmount} and its elements
  const lead = [];   // a face's lead keys: {key, value, control}

  function slider(parent, id, label, unit) {
    const wrap = document.createElement('label');
    wrap.textContent = label + ' ';
    const u = document.createElement('span');
    u.className = 'unit';
    u.textContent = unit ? '(' + unit + ')' : '';
    wrap.appendChild(u);
    const range = document.createElement('input');
    range.type = 'range';
    range.id = id + '-slider';
    range.setAttribute('aria-label', label + ' slider');
    const number = document.createElement('input');
    number.type = 'number';
    number.step = 'any';
    number.id = id + '-number';
    number.setAttribute('aria-label', label);
    wrap.appendChild(range);
    wrap.appendChild(number);
    parent.appendChild(wrap);
    return {wrap, range, number, unit: u};
  }

  function select(parent, id, label, aria) {
    const wrap = document.createElement('label');
    wrap.textContent = label + ' ';
    const element = document.createElement('select');
    element.id = id;
    element.setAttribute('aria-label', aria);
    wrap.appendChild(element);
    parent.appendChild(wrap);
    return element;
  }

  // A slider and its number field move together; `set(value)` takes every accepted value.
  function bind(control, set, accept) {
    control.range.addEventListener('input', () => {
      control.number.value = control.range.value;
      set(Number(control.range.value));
    });
    control.number.addEventListener('change', () => {
      const v = Number(control.number.value);
      if (!accept(v)) return;
      control.range.value = v;
      set(v);
    });
  }

  function setRange(control, lo, hi) {
    control.range.min = lo;
    control.range.max = hi;
    control.range.step = (hi - lo) / 1000;
  }

  function startRange(g, key) {
    const t = geometry[GEARS[g]];
    switch (key) {
      case 'start_roll_deg': return [t.sap_roll_deg, t.tip_roll_deg];
      case 'start_diameter': return [t.sap_diameter, t.outside_diameter];
      case 'start_percent': return [0, 100];
      default: return [0, t.path_length];
    }
  }
  function startUnit(key) {
    if (key === 'start_roll_deg') return 'deg';
    if (key === 'start_percent') return '%';
    return units.input.length.label;
  }

  function buildGear(g) {
    const own = data.model_relief[g];
    const box = $('gear-' + g);
    const h = document.createElement('h2');
    h.textContent = GEARS[g] === 'pinion' ? 'Pinion relief' : 'Gear relief';
    box.appendChild(h);
    const shape = select(box, GEARS[g] + '-shape', 'shape', GEARS[g] + ' relief shape');
    for (const s of SHAPES) shape.add(new Option(s, s));
    if (own.type === null) shape.add(new Option('the model\'s own (' + own.model_type + ')', 'model'));
    const key = select(box, GEARS[g] + '-start-key', 'start given as', GEARS[g] + ' relief start given as');
    const keys = geometry.start_keys.slice();
    if (own.type !== null && own.type !== 'none' && !keys.includes(own.start_key)) keys.push(own.start_key);
    for (const k of keys) key.add(new Option(START_LABELS[k], k));
    const start = slider(box, GEARS[g] + '-start', 'start', '');
    const amount = slider(box, GEARS[g] + '-amount', 'amount', units.input.deviation.label);
    // Root relief of the same shape, from its start roll angle down to the root form point, where
    // it reaches its amount (the model's root_start_roll_deg and root_amount; amount 0 = none).
    const rootStart = slider(box, GEARS[g] + '-root-start', 'root relief start roll angle', 'deg');
    const rootAmount = slider(box, GEARS[g] + '-root-amount', 'root relief amount', units.input.deviation.label);
    const gear = {shape, key, start, amount, rootStart, rootAmount, value: null};
    gears[g] = gear;
    shape.addEventListener('change', () => { gear.value.shape = shape.value; changed(); });
    key.addEventListener('change', () => {
      // A start given another way begins in the middle of its range.
      const [lo, hi] = startRange(g, key.value);
      gear.value.startKey = key.value;
      gear.value.start = Number(G.Explorer.significant((lo + hi) / 2, 6));
      showGear(g);
      changed();
    });
    for (const [control, field] of [[start, 'start'], [amount, 'amount'], [rootStart, 'rootStart'], [rootAmount, 'rootAmount']]) {
      bind(control, (v) => { gear.value[field] = v; changed(); }, Number.isFinite);
    }
  }

  const LEAD_LABELS = {
    'lead_modification.pinion.crowning': 'pinion crowning C_β',
    'lead_modification.gear.crowning': 'gear crowning C_β',
    'mesh.misalignment': 'misalignment f_ma',
    'lead_modification.pinion.end_relief_i.amount': 'pinion end relief C_I at end I',
    'lead_modification.pinion.end_relief_i.length': 'its length L_I',
    'lead_modification.pinion.end_relief_ii.amount': 'pinion end relief C_II at end II',
    'lead_modification.pinion.end_relief_ii.length': 'its length L_II',
  };

  // The lead sliders of a face: deviations up to four times the unmodified face's mean elastic
  // approach (the size of lead corrections that matter), misalignment as much either way, end
  // relief lengths up to half the face width; a model value beyond that widens the range.
  function buildLead(approach) {
    if (!data.lead.length) return;
    const box = $('lead');
    box.hidden = false;
    const h = document.createElement('h2');
    h.textContent = 'Lead modification and misalignment (face of ' + geometry.slices + ' slices)';
    box.appendChild(h);
    const dev = 4 * approach * units.input.deviation.per_si;
    for (const item of data.lead) {
      const id = item.key.replace(/[._]/g, '-');
      const control = slider(box, id, LEAD_LABELS[item.key] || item.key, item.unit);
      const length = item.key.endsWith('.length');
      const top = Math.max(length ? geometry.face_width / 2 : dev, 1.5 * Math.abs(item.value));
      setRange(control, item.key === 'mesh.misalignment' ? -top : 0, top);
      const entry = {key: item.key, value: item.value, model: item.value, control};
      lead.push(entry);
      bind(control, (v) => { entry.value = v; entry.dirty = true; changed(); }, Number.isFinite);
      showLead(entry);
    }
  }
  function showLead(entry) {
    entry.control.range.value = entry.value;
    entry.control.number.value = entry.value;
    entry.dirty = true;
  }

  // A root relief start to show while a gear has none: a quarter of the way up its active profile.
  function rootStartDefault(g) {
    const t = geometry[GEARS[g]];
    return Number(G.Explorer.significant(t.sap_roll_deg + 0.25 * (t.tip_roll_deg - t.sap_roll_deg), 6));
  }

  // A gear's slider values from a relief of the page's data (the model's own or a design's).
  function reliefValue(g, r) {
    return {shape: r.type, startKey: r.start_key, start: r.start, amount: r.amount,
            rootStart: r.root_amount > 0 ? r.root_start : rootStartDefault(g), rootAmount: r.root_amount};
  }

  function modelValue(g) {
    const own = data.model_relief[g];
    if (own.type === null) {
      return {shape: 'model', startKey: 'start_roll_deg', start: geometry[GEARS[g]].tip_roll_deg - 1, amount: 0,
              rootStart: rootStartDefault(g), rootAmount: 0};
    }
    return reliefValue(g, own);
  }

  function showGear(g) {
    const gear = gears[g], v = gear.value;
    gear.shape.value = v.shape;
    gear.key.value = v.startKey;
    const [lo, hi] = startRange(g, v.startKey);
    setRange(gear.start, lo, hi);
    gear.start.unit.textContent = '(' + startUnit(v.startKey) + ')';
    gear.start.range.value = v.start;
    gear.start.number.value = v.start;
    const amountMax = Math.max(Number(gear.amount.range.max) || 0, 1.5 * v.amount);
    setRange(gear.amount, 0, amountMax);
    gear.amount.range.value = v.amount;
    gear.amount.number.value = v.amount;
    const t = geometry[GEARS[g]];
    setRange(gear.rootStart, Math.min(t.form_roll_deg, v.rootStart), Math.max(t.tip_roll_deg, v.rootStart));
    gear.rootStart.range.value = v.rootStart;
    gear.rootStart.number.value = v.rootStart;
    setRange(gear.rootAmount, 0, Math.max(Number(gear.amount.range.max) || 0, 1.5 * v.rootAmount));
    gear.rootAmount.range.value = v.rootAmount;
    gear.rootAmount.number.value = v.rootAmount;
    const editable = v.shape !== 'model' && v.shape !== 'none';
    for (const c of [gear.key, gear.start.range, gear.start.number, gear.amount.range, gear.amount.number,
                     gear.rootStart.range, gear.rootStart.number, gear.rootAmount.range, gear.rootAmount.number]) {
      c.disabled = !editable;
    }
  }

  // --- Evaluation and charts ----------------------------------------------------------------

  const charts = {};
  const COLOURS = ['#1f77b4', '#7f7f7f', '#d62728', '#2ca02c', '#9467bd', '#8c564b', '#e377c2', '#17becf'];

  function chart(id, xLabel, yLabel, series, scatter) {
    const opts = {
      width: 560, height: 300,
      scales: {x: {time: false}},
      axes: [{label: xLabel}, {label: yLabel, size: 80, values: (u, ticks) => ticks.map(tickText)}],
      series: [{label: xLabel}].concat(series.map((s, i) => ({
        label: s, stroke: COLOURS[i % COLOURS.length], width: 1.5,
        points: {show: !!scatter},
      }))),
      legend: {live: false},
      cursor: {drag: {x: false, y: false}},
    };
    const empty = [[0, 1]].concat(series.map(() => [null, null]));
    charts[id] = new uPlot(opts, empty, $(id));
  }

  // Axis numbers with the digits their spacing needs (uPlot's default rounds 9.5e-4 to 0.001).
  function tickText(v) {
    if (v === 0) return '0';
    const a = Math.abs(v);
    return a < 1e-2 || a >= 1e6 ? v.toExponential(2) : String(Number(v.toPrecision(4)));
  }

  // uPlot wants one series per curve with a fixed count: the charts are rebuilt if it changes.
  function setSeries(id, xLabel, yLabel, names, columns, scatter) {
    const c = charts[id];
    if (!c || c.series.length !== names.length + 1 || names.some((n, i) => c.series[i + 1].label !== n)) {
      if (c) c.destroy();
      chart(id, xLabel, yLabel, names, scatter);
    }
    charts[id].setData(columns);
  }

  function scaled(array, factor) {
    const out = new Array(array.length);
    for (let i = 0; i < array.length; ++i) out[i] = array[i] * factor;
    return out;
  }

  function harrisTorques() {
    const top = 2 * data.torque, n = 15;
    const t = [];
    for (let i = 1; i <= n; ++i) t.push(top * i / n);
    return t;
  }

  function applyDesign() {
    for (let g = 0; g < 2; ++g) {
      const v = gears[g].value;
      const error = v.shape === 'model' ? ex.useModelRelief(g)
          : ex.setRelief(g, v.shape, v.startKey, v.start, v.amount, v.rootStart, v.rootAmount);
      if (error) return error;
    }
    for (const entry of lead) {
      if (!entry.dirty) continue;
      const error = ex.setFaceKey(entry.key, entry.value);
      if (error) return error;
      entry.dirty = false;
    }
    return ex.setTorque(state.torque);
  }

  // The colours of the line-load map, low to high (viridis' ends and middle).
  const RAMP = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  function rampColour(f) {
    const x = Math.min(Math.max(f, 0), 1) * (RAMP.length - 1), i = Math.min(Math.floor(x), RAMP.length - 2), t = x - i;
    const c = RAMP[i].map((a, n) => Math.round(a + (RAMP[i + 1][n] - a) * t));
    return 'rgb(' + c.join(',') + ')';
  }

  // The line load over roll angle × face position as a uPlot chart whose axes are the roll angle
  // and the face position, each slice's cell painted in the draw hook.
  function lineLoadMap(roll, y, width, values, peak, lineUnit) {
    state.heat = {roll, y, width, values, peak};
    const id = 'chart-line-load';
    if (!charts[id]) {
      const half = geometry.face_width / 2 / units.input.length.per_si * units.summary.length.per_si;
      const opts = {
        width: 560, height: 300,
        scales: {x: {time: false}, y: {auto: false, range: [-half, half]}},
        axes: [{label: 'pinion roll angle at the face centre, deg'},
               {label: 'face position y, ' + units.summary.length.label + ' (end I below)', size: 80,
                values: (u, ticks) => ticks.map(tickText)}],
        series: [{label: 'roll'}, {label: 'line load', stroke: 'transparent', points: {show: false}}],
        legend: {show: false},
        cursor: {drag: {x: false, y: false}},
        hooks: {draw: [(u) => {
          const h = state.heat;
          if (!h) return;
          const ctx = u.ctx, M = h.roll.length, N = h.y.length;
          const dr = M > 1 ? h.roll[1] - h.roll[0] : 1;
          ctx.save();
          ctx.beginPath();
          ctx.rect(u.bbox.left, u.bbox.top, u.bbox.width, u.bbox.height);
          ctx.clip();
          for (let j = 0; j < N; ++j) {
            const top = u.valToPos(h.y[j] + h.width / 2, 'y', true), bottom = u.valToPos(h.y[j] - h.width / 2, 'y', true);
            for (let k = 0; k < M; ++k) {
              const left = u.valToPos(h.roll[k] - dr / 2, 'x', true), right = u.valToPos(h.roll[k] + dr / 2, 'x', true);
              ctx.fillStyle = rampColour(h.values[j * M + k] / h.peak);
              ctx.fillRect(left, top, right - left + 1, bottom - top + 1);
            }
          }
          ctx.restore();
        }]},
      };
      charts[id] = new uPlot(opts, [[roll[0], roll[roll.length - 1]], [null, null]], $(id));
    } else {
      charts[id].setData([[roll[0], roll[roll.length - 1]], [null, null]]);
    }
    $('caption-line-load').textContent = 'Line load over the face and the mesh cycle (' + y.length + ' slices): colour from ' +
        'dark violet (0) through green to yellow (' + G.Explorer.significant(peak, 4) + ' ' + lineUnit +
        ', the peak)';
  }

  function sliceColumns(name, M, factor) {
    const flat = ex.array(name), columns = [];
    for (let j = 0; j * M < flat.length; ++j) columns.push(scaled(flat.subarray(j * M, (j + 1) * M), factor));
    return columns;
  }

  // The charts and numbers of a sliced model (kind face or bevel).
  function drawSliced(summary, roll) {
    const dev = units.summary.deviation, stress = units.summary.stress, M = summary.positions;
    const line = summary.line_load_unit, length = units.summary.length;
    if (kind === 'face') {
      const y = scaled(ex.array('face_position_m'), length.per_si);
      const rows = sliceColumns('line_load_N_per_m', M, line.per_si);
      const N = rows.length;
      // Five slices from end I to end II.
      const names = [], columns = [roll];
      for (const f of [0, 0.25, 0.5, 0.75, 1]) {
        const j = Math.round(f * (N - 1));
        const label = 'y = ' + G.Explorer.significant(y[j], 4) + ' ' + length.label;
        if (names.includes(label)) continue;
        names.push(label);
        columns.push(rows[j]);
      }
      setSeries('chart-load', 'pinion roll angle at the face centre, deg', 'line load, ' + line.label, names, columns);
      const cycle = scaled(ex.array('cycle_line_load_N_per_m'), line.per_si);
      setSeries('chart-face', 'face position y, ' + length.label, 'cycle-mean line load, ' + line.label, ['current'],
                [y, cycle], true);
      const flat = [];
      let peak = 0;
      for (const r of rows) for (const v of r) { flat.push(v); peak = Math.max(peak, v); }
      lineLoadMap(roll, y, geometry.face_width / geometry.slices / units.input.length.per_si * length.per_si, flat,
                  peak > 0 ? peak : 1, line.label);
      $('face-load-factor').textContent = summary.face_load_factor_text;
      $('face-load-factor-detail').textContent = 'at y = ' + summary.face_load_factor_position_text +
          '; unmodified face ' + G.Explorer.significant(summary.unmodified_face_load_factor, 4) +
          '; peak line load ' + summary.peak_line_load_text;
    } else {
      const share = sliceColumns('slice_load_share', M, 1);
      const names = share.map((_, j) => 'slice ' + (j + 1) + (j === 0 ? ' (heel)' : j === share.length - 1 ? ' (toe)' : ''));
      setSeries('chart-load', 'virtual pinion roll angle of the heel slice, deg', 'share of the torque', names,
                [roll].concat(share));
      const ste = sliceColumns('slice_ste_m', M, dev.per_si);
      setSeries('chart-face', 'virtual pinion roll angle of the heel slice, deg', 'slice STE, ' + dev.label, names,
                [roll].concat(ste));
      const table = $('slice-table');
      table.textContent = '';
      const head = table.insertRow();
      for (const t of ['slice', 'cone distance, ' + length.label, 'module, ' + length.label, 'face width, ' + length.label,
                       'equivalent teeth', 'PTP STE', 'mean load share']) {
        const th = document.createElement('th');
        th.textContent = t;
        head.appendChild(th);
      }
      summary.slices.forEach((x, j) => {
        const row = table.insertRow();
        for (const t of [names[j], G.Explorer.significant(x.cone_distance_m * length.per_si, 5),
                         G.Explorer.significant(x.module_m * length.per_si, 4),
                         G.Explorer.significant(x.face_width_m * length.per_si, 4),
                         x.equivalent_teeth + ' / ' + x.gear_equivalent_teeth, x.ste_ptp_text, x.load_share_text]) {
          row.insertCell().textContent = t;
        }
      });
    }
    const pinion = scaled(ex.pinionStress(), stress.per_si), gear = scaled(ex.gearStress(), stress.per_si);
    setSeries('chart-stress', rollLabel(), 'fillet stress, ' + stress.label, ['pinion', 'gear'], [roll, pinion, gear]);
  }

  function rollLabel() {
    return kind === 'face' ? 'pinion roll angle at the face centre, deg'
        : kind === 'bevel' ? 'virtual pinion roll angle of the heel slice, deg' : 'pinion roll angle, deg';
  }

  function drawHarris(torques) {
    const dev = units.summary.deviation;
    const harris = scaled(ex.harrisPtp(), dev.per_si);
    const hNames = ['current'], hColumns = [torques, harris];
    if (state.harrisUnmodified) { hNames.push('unmodified'); hColumns.push(state.harrisUnmodified); }
    if (state.pinned) { hNames.push('pinned: ' + state.pinned.title); hColumns.push(state.pinned.harris); }
    setSeries('chart-harris', 'torque, ' + units.input.torque.label, 'PTP STE, ' + dev.label, hNames, hColumns, true);
  }

  // A sliced model's Harris map, after its static redraw; a newer change drops it.
  function harrisRedraw(generation) {
    if (generation !== state.generation) return;
    const t0 = performance.now();
    const torques = harrisTorques();
    const error = ex.harris(torques);
    if (error) { status(error, true); return; }
    drawHarris(torques);
    state.harrisMs = performance.now() - t0;
    state.harrisCount += 1;
    $('static-detail').textContent = $('static-detail').textContent.replace(/; Harris map.*$/, '') +
        '; Harris map ' + state.harrisMs.toFixed(2) + ' ms after it';
  }

  function staticRedraw() {
    const t0 = performance.now();
    let error = applyDesign();
    if (!error) error = ex.evaluateStatic();
    const torques = harrisTorques();
    // A sliced model's Harris map (15 solves of every slice) follows the redraw (harrisRedraw):
    // the STE, load sharing and K_Hβ are drawn first.
    if (!error && kind === 'spur') error = ex.harris(torques);
    if (error) {
      status(error, true);
      return false;
    }
    const t1 = performance.now();
    const summary = JSON.parse(ex.staticSummary());
    const dev = units.summary.deviation, force = units.summary.force, stress = units.summary.stress;
    const roll = Array.from(ex.rollAngleDeg());
    const ste = scaled(ex.ste(), dev.per_si), unmodified = scaled(ex.unmodifiedSte(), dev.per_si);
    const steNames = ['current', 'unmodified'], steColumns = [roll, ste, unmodified];
    if (state.pinned) { steNames.push('pinned: ' + state.pinned.title); steColumns.push(state.pinned.ste); }
    setSeries('chart-ste', rollLabel(), 'STE, ' + dev.label, steNames, steColumns);
    if (kind !== 'spur') {
      drawSliced(summary, roll);
    } else {
    const loads = ex.pairLoad(), P = summary.pairs, M = summary.positions;
    const loadNames = [], loadColumns = [roll];
    for (let p = 0; p < P; ++p) {
      let any = false;
      const column = new Array(M);
      for (let k = 0; k < M; ++k) { column[k] = loads[p * M + k] * force.per_si; any = any || column[k] > 0; }
      if (!any) continue;
      loadNames.push('pair ' + p);
      loadColumns.push(column);
    }
    setSeries('chart-load', 'pinion roll angle, deg', 'tooth pair load, ' + force.label, loadNames, loadColumns);
    const ps = ex.pinionStress(), gs = ex.gearStress();
    const pinion = new Array(M).fill(0), gear = new Array(M).fill(0);
    for (let p = 0; p < P; ++p) {
      for (let k = 0; k < M; ++k) {
        pinion[k] = Math.max(pinion[k], ps[p * M + k] * stress.per_si);
        gear[k] = Math.max(gear[k], gs[p * M + k] * stress.per_si);
      }
    }
    setSeries('chart-stress', 'pinion roll angle, deg', 'fillet stress, ' + stress.label, ['pinion', 'gear'],
              [roll, pinion, gear]);
    }
    if (kind === 'spur') drawHarris(torques);
    $('ptp-ste').textContent = summary.ste_ptp_text;
    $('ptp-ste-others').textContent = 'unmodified ' + G.Explorer.significant(summary.unmodified_ste_ptp_m * dev.per_si, 4) + ' ' + dev.label;
    $('contact-ratio').textContent = summary.contact_ratio_text;
    $('loaded-contact-ratio').textContent = kind === 'spur' ? 'loaded: ' + G.Explorer.significant(summary.loaded_contact_ratio, 4) : '';
    $('fillet-stress').textContent = summary.max_fillet_stress_text.join(' / ');
    const t2 = performance.now();
    state.lastStatic = summary;
    state.staticMs = t2 - t0;
    state.staticTiming = {total: t2 - t0, evaluation: t1 - t0, charts: t2 - t1};
    state.staticCount += 1;
    $('static-time').textContent = (t2 - t0).toFixed(2) + ' ms';
    $('static-detail').textContent = 'evaluation ' + (t1 - t0).toFixed(2) + ' ms, charts ' + (t2 - t1).toFixed(2) + ' ms';
    // A solve that did not converge is said, not shown as a result.
    if (summary.converged === false) {
      status('the static solution did not converge for this design: its numbers are not shown as results', true);
      $('ptp-ste').textContent = 'not converged';
      return false;
    }
    status('Ready: ' + data.title, false);
    return true;
  }

  function bandSpeeds(count) {
    const lo = Number($('rpm-from').value), hi = Number($('rpm-to').value);
    if (!(lo > 0) || !(hi > lo)) return [];
    const speeds = [];
    for (let i = 0; i < count; ++i) speeds.push(lo + (hi - lo) * i / (count - 1));
    return speeds;
  }

  // A survey over the band, solved in pieces with a yield to the page between them: chunks of 8
  // speeds for one mesh; a speed at a time for slices, whose steady states take tens of
  // milliseconds each. The evaluator continues a piece where the last one ended (the first speed
  // of each chunk of 8 from the static state, the others from their predecessor's orbit), so the
  // pieces give what the whole list gives at once; a newer change stops it.
  // The refined survey of a design waits for its coarse one to end (the two would interleave their
  // pieces); a survey of an older design stops at its next piece.
  function survey(count, refined) {
    const generation = state.generation;
    if (state.surveyBusy === generation) {
      state.surveyQueued = {generation, count, refined};
      return;
    }
    state.surveyBusy = generation;
    const done = () => {
      if (state.surveyBusy === generation) state.surveyBusy = null;
      const queued = state.surveyQueued;
      state.surveyQueued = null;
      if (queued && queued.generation === state.generation) survey(queued.count, queued.refined);
    };
    const speeds = bandSpeeds(count);
    const piece = kind === 'spur' ? 8 : 1;
    const results = [];
    const t0 = performance.now();
    $('survey-state').textContent = (refined ? 'refining: ' : 'coarse survey: ') + '0 of ' + speeds.length + ' speeds';
    const step = (from) => {
      if (generation !== state.generation) { done(); return; }
      const error = ex.survey(speeds.slice(from, from + piece), from);
      if (error) { status(error, true); done(); return; }
      for (const r of JSON.parse(ex.surveyResult())) results.push(r);
      if (results.length < speeds.length) {
        $('survey-state').textContent = (refined ? 'refining: ' : 'coarse survey: ') + results.length + ' of ' + speeds.length + ' speeds';
        setTimeout(() => step(from + piece), 0);
        return;
      }
      const ms = performance.now() - t0;
      state.survey = results;
      state.dynamicMs = ms;
      state.surveyCount += 1;
      state.surveyLog.push({refined, ms, speeds: results.length});
      drawSurvey(results, refined, ms);
      done();
    };
    if (speeds.length) setTimeout(() => step(0), 0);
    else done();
  }

  function drawSurvey(results, refined, ms) {
    const rpm = results.map((r) => r.rpm);
    // The dynamic load factor: one tooth pair's largest dynamic load over its mesh's nominal load
    // (W; for slices the slice's own, docs/dynamic.md), beside the dynamic factor.
    const names = ['dynamic factor', 'dynamic load factor'];
    const columns = [rpm, results.map((r) => r.dynamic_factor), results.map((r) => r.dynamic_load_factor)];
    if (state.pinned && state.pinned.survey && state.pinned.survey.length === results.length &&
        state.pinned.survey.every((r, i) => r.rpm === rpm[i])) {
      names.push('pinned: ' + state.pinned.title);
      columns.push(state.pinned.survey.map((r) => r.dynamic_factor));
    }
    setSeries('chart-dynamic', 'pinion speed, rpm', 'factor', names, columns, true);
    let worst = results[0];
    for (const r of results) if (r.dynamic_factor > worst.dynamic_factor) worst = r;
    const unsettled = results.filter((r) => !r.settled).length;
    const loss = results.filter((r) => r.contact_loss).map((r) => r.rpm.toFixed(0));
    $('max-dynamic-factor').textContent = G.Explorer.significant(worst.dynamic_factor, 4) + ' at ' + worst.rpm.toFixed(0) + ' rpm';
    $('survey-state').textContent = (refined ? 'refined: ' : 'coarse: ') + results.length + ' speeds' +
        (unsettled ? ', ' + unsettled + ' without an orbit (window statistics)' : '') +
        (loss.length ? ', contact loss at ' + loss.join(', ') + ' rpm' : '');
    $('dynamic-time').textContent = ms.toFixed(1) + ' ms';
    $('dynamic-detail').textContent = results.length + ' steady states, ' + (ms / results.length).toFixed(2) + ' ms each';
  }

  // Speeds of the survey while the controls move (coarse) and once they rest (refined). A sliced
  // model's steady state costs its slices' pairs (HELICAL-1: 48 slices, 240 pairs, tens of ms each
  // in the browser; docs/explore.md): its survey is coarser, with every slice.
  const SURVEY_SPEEDS = {spur: [12, 48], bevel: [12, 48], face: [8, 24]};
  let COARSE = 12, REFINED = 48;

  function changed() {
    state.generation += 1;
    if (!staticRedraw()) return;
    if (kind !== 'spur') {
      const generation = state.generation;
      setTimeout(() => harrisRedraw(generation), 0);
    }
    survey(COARSE, false);
    clearTimeout(state.restTimer);
    // Refined once the controls have rested.
    state.restTimer = setTimeout(() => survey(REFINED, true), 600);
  }

  // --- The design as a model ----------------------------------------------------------------

  function designYaml() {
    let text = data.base_yaml.replace('@@TORQUE@@', G.Explorer.formatReal(state.torque));
    for (const entry of lead) text = text.replace('@@' + entry.key + '@@', G.Explorer.formatReal(entry.value));
    text += 'modification:\n';
    for (let g = 0; g < 2; ++g) {
      const v = gears[g].value;
      text += v.shape === 'model' ? data.model_relief[g].yaml
          : ex.reliefYaml(g, v.shape, v.startKey, v.start, v.amount, v.rootStart, v.rootAmount);
    }
    return text;
  }
  state.designYaml = designYaml;

  function download() {
    const blob = new Blob([designYaml()], {type: 'application/x-yaml'});
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = (data.file_stem || 'design') + '-explored.yaml';
    document.body.appendChild(a);
    a.click();
    setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
  }

  // A design: each gear's relief (null: the model's own) and, for a face, the lead keys it sets
  // (any other key the model's own value).
  function loadDesign(index) {
    const d = designs[index];
    for (let g = 0; g < 2; ++g) {
      const r = d.relief[g];
      gears[g].value = r === null ? modelValue(g) : reliefValue(g, r);
      showGear(g);
    }
    for (const entry of lead) {
      entry.value = Object.prototype.hasOwnProperty.call(d.lead, entry.key) ? d.lead[entry.key] : entry.model;
      showLead(entry);
    }
    changed();
  }

  // The model's own relief, the unmodified gears (unless a design of the page is that already: no
  // profile or lead modification, the model's misalignment) and the designs the page was written with.
  const NONE = {type: 'none', start_key: 'start_roll_deg', start: 0, amount: 0, root_start: 0, root_amount: 0};
  const UNMODIFIED_LEAD = {};
  for (const item of data.lead) if (item.key !== 'mesh.misalignment') UNMODIFIED_LEAD[item.key] = 0;
  const designs = [{title: 'the model\'s relief', relief: [null, null], lead: {}}]
      .concat(data.designs.some((d) => d.title === 'unmodified') ? []
              : [{title: 'unmodified', relief: [NONE, NONE], lead: UNMODIFIED_LEAD}])
      .concat(data.designs);

  function setKindCaptions() {
    $('figure-face').hidden = false;
    $('static-label').textContent = 'static redraw (STE, load sharing' + (kind === 'face' ? ', line loads, K_Hβ' : ', slices') +
        '; the 15-torque Harris map after it)';
    if (kind === 'face') {
      $('row-face-load-factor').hidden = false;
      $('figure-line-load').hidden = false;
      $('caption-ste').textContent = 'Static transmission error of the face (at the transverse pinion base radius) over the mesh cycle';
      $('caption-load').textContent = 'Load sharing over the face: the line load of five slices from end I to end II';
      $('caption-face').textContent = 'Load distribution over the face: each slice\'s line load averaged over the mesh cycle (K_Hβ its peak, extrapolated to the face ends, over its mean)';
      $('caption-stress').textContent = 'Fillet stress over the mesh cycle (largest over the slices and pairs)';
      $('caption-dynamic').textContent = 'Dynamic factor over the speed band (the largest dynamic over the largest static ' +
          'tooth pair load of any slice): the face\'s ' + geometry.slices + ' slices in the torsional model; the survey is ' +
          COARSE + ' speeds while the controls move, ' + REFINED + ' once they rest';
    } else {
      $('figure-slices').hidden = false;
      $('caption-ste').textContent = 'Static transmission error of the bevel pair (at the heel slice\'s virtual pinion base radius) over the mesh cycle';
      $('caption-load').textContent = 'Load sharing between the Tredgold slices: each slice\'s share of the torque';
      $('caption-face').textContent = 'Each slice\'s STE along its own line of action';
      $('caption-stress').textContent = 'Fillet stress over the mesh cycle (largest over the slices and pairs)';
      $('caption-dynamic').textContent = 'Dynamic factor over the bevel pinion\'s speed band (the largest dynamic over the ' +
          'largest static tooth pair load of any slice): the ' + geometry.slices +
          ' Tredgold slices on the virtual drive (inertias J/cos² δ)';
    }
  }

  // --- Start ----------------------------------------------------------------------------------

  async function start() {
    $('title').textContent = 'Relief explorer: ' + data.title;
    document.title = 'Relief explorer: ' + data.title;
    $('origin').textContent = data.origin;
    $('footer').textContent = 'Written by gearopt ' + data.version + '. The evaluator is GearOpt\'s models/ compiled to ' +
        'WebAssembly; charts by uPlot (MIT licence, in the page).';
    const module = await createGearoptExplorer({wasmBinary: bytesOfBase64($('gearopt-wasm').textContent)});
    G = module;
    ex = new module.Explorer();
    const error = ex.load(JSON.stringify(data.document));
    if (error) { fail(error); return; }
    units = JSON.parse(ex.units());
    geometry = JSON.parse(ex.geometry());
    state.geometry = geometry;
    kind = ex.kind();
    state.kind = kind;
    [COARSE, REFINED] = SURVEY_SPEEDS[kind];
    state.surveySpeeds = {coarse: COARSE, refined: REFINED};
    state.torque = data.torque;
    const unmodifiedPtp = [];
    // The unmodified Harris curve, once: it does not change with the relief.
    for (let g = 0; g < 2; ++g) ex.setRelief(g, 'none', 'start_roll_deg', 0, 0, 0, 0);
    // A face's unmodified gears have no lead modification either (the model's misalignment stays).
    for (const item of data.lead) if (item.key !== 'mesh.misalignment') ex.setFaceKey(item.key, 0);
    const harrisError = ex.harris(harrisTorques());
    if (!harrisError) state.harrisUnmodified = scaled(ex.harrisPtp(), units.summary.deviation.per_si);
    for (let g = 0; g < 2; ++g) {
      buildGear(g);
      gears[g].value = modelValue(g);
    }
    // The amount sliders reach four times the unmodified gears' PTP STE, or 1.5 times the largest
    // amount of a design to load.
    ex.evaluateStatic();
    const first = JSON.parse(ex.staticSummary());
    let amountMax = 4 * first.ste_ptp_m * units.input.deviation.per_si;
    if (kind !== 'spur') {
      // A face's PTP STE can be a fraction of a micrometre: the relief reaches four times the mean
      // elastic approach instead (the size a tip relief is made to).
      const ste = ex.unmodifiedSte();
      let mean = 0;
      for (const v of ste) mean += v / ste.length;
      amountMax = Math.max(amountMax, 4 * Math.abs(mean) * units.input.deviation.per_si);
      buildLead(Math.abs(mean));
      setKindCaptions();
    }
    for (const d of designs) for (const r of d.relief) if (r) amountMax = Math.max(amountMax, 1.5 * r.amount, 1.5 * r.root_amount);
    for (let g = 0; g < 2; ++g) {
      setRange(gears[g].amount, 0, amountMax);
      showGear(g);
    }
    $('torque-unit').textContent = '(' + units.input.torque.label + ')';
    const torque = {range: $('torque-slider'), number: $('torque-number')};
    setRange(torque, data.torque / 20, 2 * data.torque);
    torque.range.value = data.torque;
    torque.number.value = data.torque;
    bind(torque, (v) => { state.torque = v; changed(); }, (v) => v > 0);
    $('rpm-from').value = data.speed_band_rpm[0];
    $('rpm-to').value = data.speed_band_rpm[1];
    for (const id of ['rpm-from', 'rpm-to']) $(id).addEventListener('change', changed);
    const list = $('design-list');
    designs.forEach((d, i) => list.add(new Option(d.title, String(i))));
    $('load-design').addEventListener('click', () => loadDesign(Number(list.value)));
    $('reset').addEventListener('click', () => loadDesign(0));
    $('download').addEventListener('click', download);
    $('pin').addEventListener('click', () => {
      const title = 'pinned ' + new Date().toLocaleTimeString();
      state.pinned = {title, ste: charts['chart-ste'].data[1].slice(), harris: charts['chart-harris'].data[1].slice(),
                      survey: state.survey.slice()};
      changed();
    });
    changed();
    state.ready = true;
  }

  start().catch((e) => fail('the evaluator did not start: ' + (e && e.message ? e.message : e)));
})();
