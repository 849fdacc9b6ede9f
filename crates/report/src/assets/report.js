/* spacewise report: the plan (zoom, pan, hover, click), the inspector, the warnings, the tables
 * and the accuracy figures, drawn from the JSON blocks the page carries. Elements are rendered
 * generically: every array of the model becomes a table, every field an element has is shown,
 * so that new fields of the model.json contract appear without a change here. */
(function () {
  'use strict';
  const SVGNS = 'http://www.w3.org/2000/svg';
  const $ = (id) => document.getElementById(id);
  const readJSON = (id) => { const e = $(id); return e ? JSON.parse(e.textContent) : null; };
  const model = readJSON('sw-model') || {};
  const meta = readJSON('sw-meta') || {};
  const timings = readJSON('sw-timings') || [];
  const reference = readJSON('sw-reference');
  const misfit = meta.misfit || null;

  // ---- small helpers -------------------------------------------------------------------
  function h(tag, props, ...kids) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(props || {})) {
      if (v == null || v === false) continue;
      if (k === 'class') e.className = v;
      else if (k === 'text') e.textContent = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else e.setAttribute(k, v === true ? '' : v);
    }
    for (const c of kids.flat(Infinity)) {
      if (c != null && c !== false) e.append(c instanceof Node ? c : String(c));
    }
    return e;
  }
  function sv(tag, attrs) {
    const e = document.createElementNS(SVGNS, tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    return e;
  }
  const UNITS = {
    thickness: 'm', height: 'm', length: 'm', offset: 'm', width: 'm', sill: 'm', residual: 'm',
    floor_elevation: 'm', base_elevation: 'm', elevation: 'm', area: 'm²', perimeter: 'm',
    reliability: '%', empty_share: '%', iou: '%',
    length_error: 'm', thickness_error: 'm', height_error: 'm', accuracy: 'm', worst: 'm',
  };
  const NAMES = {
    source_label: 'label', floor_elevation: 'floor elevation', base_elevation: 'base elevation',
    thickness_source: 'thickness', height_source: 'height', empty_share: 'seen empty',
    reveal_points: 'reveal points', through_points: 'points seen through', type: 'type',
    length_error: '|Δ| length', thickness_error: '|Δ| thickness', height_error: '|Δ| height',
    iou: 'IoU',
  };
  const human = (k) => NAMES[k] || k.replace(/_/g, ' ');
  const isShare = (k) => UNITS[k] === '%' || /precision|recall|completeness|correctness|iou/.test(k);
  function unitOf(path) {
    const k = path[path.length - 1];
    if (isShare(k)) return '%';
    if (path[0] === 'evidence' && k === 'residual') return 'm';
    return UNITS[k] || (/_error$|elevation$/.test(k) ? 'm' : '');
  }
  function group3(n) { return String(n).replace(/\B(?=(\d{3})+(?!\d))/g, '\u2009'); }
  function fmt(v, unit) {
    if (typeof v !== 'number') return String(v);
    const t = unit === '%' ? (v * 100).toFixed(1) : unit === 'm²' ? v.toFixed(2) : unit === 'm' ? v.toFixed(3)
      : Number.isInteger(v) ? group3(v) : String(+v.toFixed(4));
    return /^-[0.]+$/.test(t) ? t.slice(1) : t; // no "-0.000"
  }
  const withUnit = (v, unit) => fmt(v, unit) + (unit ? (unit === '%' ? ' %' : ' ' + unit) : '');
  const dist = (a, b) => Math.hypot(b[0] - a[0], b[1] - a[1]);
  const isPoint = (v) => Array.isArray(v) && v.length >= 2 && v.length <= 3 && v.every((x) => typeof x === 'number');
  const isPointList = (v) => Array.isArray(v) && v.length > 0 && v.every(isPoint);
  // Known keys first, in the order a surveyor reads them; any other key after them.
  const FIRST = ['id', 'door', 'source_label', 'type', 'kind', 'thickness', 'length', 'width', 'height', 'area', 'offset', 'sill',
    'floor_elevation', 'base_elevation', 'reliability', 'wall', 'spaces', 'thickness_source', 'height_source', 'points', 'residual'];
  const rank = (k) => { const i = FIRST.indexOf(k); return i < 0 ? FIRST.length : i; };
  const ordered = (entries) => entries.slice().sort((a, b) => rank(a[0]) - rank(b[0]));
  function get(o, path) { for (const k of path) o = o == null ? undefined : o[k]; return o; }

  // ---- the elements ----------------------------------------------------------------------
  // Every array of objects with string ids in the model is a kind of element.
  const KIND_NAMES = { spaces: 'room', walls: 'wall', openings: 'opening', storeys: 'storey', slabs: 'slab' };
  const kindName = (k) => KIND_NAMES[k] || k.replace(/s$/, '');
  const elements = new Map(); // id -> { kind, item, nodes: [], rows: [], labels: [] }
  const collections = Object.entries(model).filter(([, v]) => Array.isArray(v) && v.length && v.every((x) => x && typeof x === 'object' && !Array.isArray(x)));
  for (const [kind, items] of collections) {
    for (const item of items) {
      if (typeof item.id === 'string' && !elements.has(item.id)) elements.set(item.id, { kind, item, nodes: [], rows: [] });
    }
  }
  const wallLength = (w) => dist(w.axis[0], w.axis[1]);
  // Who refers to whom: any string field (or list of strings) naming another element's id.
  const referrers = new Map();
  for (const [id, e] of elements) {
    const walk = (v) => {
      if (typeof v === 'string') {
        if (v !== id && elements.has(v)) {
          if (!referrers.has(v)) referrers.set(v, new Set());
          referrers.get(v).add(id);
        }
      } else if (Array.isArray(v)) v.forEach(walk);
      else if (v && typeof v === 'object') Object.values(v).forEach(walk);
    };
    Object.entries(e.item).forEach(([k, v]) => { if (k !== 'id') walk(v); });
  }
  // Connectivity and other id-less lists name elements too.
  const warningsOf = new Map();
  (meta.warnings || []).forEach((w, i) => w.elements.forEach((id) => {
    if (!warningsOf.has(id)) warningsOf.set(id, []);
    warningsOf.get(id).push(i);
  }));

  // ---- colours -----------------------------------------------------------------------------
  const ROOM_FILLS = ['#8fb8de', '#f2c38f', '#a9d6a0', '#e7a6b5', '#c3b2e3', '#f3e08a', '#9fd8d4', '#d9b38c', '#b8c7d9', '#e0c2e8'];
  const CLASS_COLOURS = { wall: '#1f262d', clutter: '#b5651d', floor: '#8795a3', ceiling: '#b48ad1', door: '#e0912b', window: '#2f93d6', beam: '#5d4037', column: '#5d4037', other: '#7d7d7d' };
  function misfitColour(m) {
    // 0–2 cm green, 5 cm amber, 10 cm and more red.
    const stops = [[0, [35, 150, 80]], [0.02, [35, 150, 80]], [0.05, [230, 170, 20]], [0.10, [205, 45, 45]]];
    const v = Math.min(m, 0.10);
    for (let i = 1; i < stops.length; i++) {
      if (v <= stops[i][0]) {
        const [a, ca] = stops[i - 1], [b, cb] = stops[i];
        const t = b > a ? (v - a) / (b - a) : 0;
        return 'rgb(' + ca.map((c, k) => Math.round(c + (cb[k] - c) * t)).join(',') + ')';
      }
    }
    return 'rgb(205,45,45)';
  }
  const UNMATCHED = '#8e44ad';
  const layers = { rooms: true, walls: true, openings: true, labels: true, reference: !!reference, misfit: !!misfit, classes: {} };
  function wallColour(id) {
    if (!(layers.misfit && misfit)) return null;
    return misfit[id] ? misfitColour(misfit[id].worst) : UNMATCHED;
  }

  // ---- points ------------------------------------------------------------------------------
  const pm = meta.points || { count: 0, classes: [] };
  const points = (function decode() {
    const n = pm.count || 0;
    const txt = n ? $('sw-points').textContent.trim() : '';
    let bytes;
    if (!n) bytes = new Uint8Array(0);
    else if (Uint8Array.fromBase64) bytes = Uint8Array.fromBase64(txt);
    else {
      const bin = atob(txt);
      bytes = new Uint8Array(bin.length);
      for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    }
    const b = bytes.buffer;
    return {
      n,
      qx: new Uint16Array(b, 0, n), qy: new Uint16Array(b, 2 * n, n), qz: new Uint16Array(b, 4 * n, n),
      cls: new Uint8Array(b, 6 * n, n),
    };
  })();
  const classCounts = new Map();
  for (let i = 0; i < points.n; i++) classCounts.set(points.cls[i], (classCounts.get(points.cls[i]) || 0) + 1);
  pm.classes.forEach((name, k) => {
    if (classCounts.has(k)) layers.classes[name] = !(name === 'floor' || name === 'ceiling');
  });

  // A local origin near the data: world coordinates of georeferenced storeys (x ≈ 690 000) are
  // too large for the float32 arithmetic of SVG and WebGL.
  let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  const grow = (p, z) => {
    lo[0] = Math.min(lo[0], p[0]); hi[0] = Math.max(hi[0], p[0]);
    lo[1] = Math.min(lo[1], p[1]); hi[1] = Math.max(hi[1], p[1]);
    if (z != null) { lo[2] = Math.min(lo[2], z); hi[2] = Math.max(hi[2], z); }
  };
  (model.spaces || []).forEach((s) => s.polygon.forEach((p) => grow(p, s.floor_elevation)));
  (model.walls || []).forEach((w) => w.axis.forEach((p) => grow(p, w.base_elevation)));
  if (!isFinite(lo[0]) && points.n) {
    const o = pm.origin, s = pm.scale;
    grow(o, o[2]); grow([o[0] + 65535 * s[0], o[1] + 65535 * s[1]], o[2] + 65535 * s[2]);
  }
  if (!isFinite(lo[0])) { lo = [-5, -5, 0]; hi = [5, 5, 3]; }
  if (!isFinite(lo[2])) { lo[2] = 0; hi[2] = 3; }
  const O = [Math.round((lo[0] + hi[0]) / 2), Math.round((lo[1] + hi[1]) / 2), Math.floor(lo[2])];
  const L = (p) => [p[0] - O[0], p[1] - O[1]];
  const bounds = { x0: lo[0] - O[0], y0: lo[1] - O[1], x1: hi[0] - O[0], y1: hi[1] - O[1] };
  // Points in the local frame, as float32 arrays shared with the 3D view.
  const P = (function () {
    const n = points.n, o = pm.origin || [0, 0, 0], s = pm.scale || [1, 1, 1];
    const x = new Float32Array(n), y = new Float32Array(n), z = new Float32Array(n);
    const ox = o[0] - O[0], oy = o[1] - O[1], oz = o[2] - O[2];
    for (let i = 0; i < n; i++) {
      x[i] = ox + points.qx[i] * s[0];
      y[i] = oy + points.qy[i] * s[1];
      z[i] = oz + points.qz[i] * s[2];
    }
    return { n, x, y, z, cls: points.cls, names: pm.classes };
  })();

  // ---- the plan ----------------------------------------------------------------------------
  // Rooms under the points, walls and openings over them (translucent, so that the wall points
  // that gave each wall show through it), labels on top.
  const plan = $('plan'), canvas = $('plan-points'), svg = $('plan-svg');
  const under = sv('g'), world = sv('g', { id: 'world' });
  const gRooms = sv('g'), gOther = sv('g'), gRef = sv('g'), gWalls = sv('g'), gOpen = sv('g');
  const gLabels = sv('g', { id: 'labels' }), gDoubt = sv('g', { id: 'uncovered' });
  under.append(gRooms, gOther, gDoubt);
  const gHi = sv('g');
  world.append(gWalls, gOpen, gRef, gHi);
  $('plan-under').append(under);
  svg.append(world, gLabels);
  const view = { cx: 0, cy: 0, s: 20, w: 1, h: 1 };
  const toScreen = (p) => [(p[0] - view.cx) * view.s + view.w / 2, view.h / 2 - (p[1] - view.cy) * view.s];
  const toLocal = (x, y) => [(x - view.w / 2) / view.s + view.cx, view.cy - (y - view.h / 2) / view.s];
  const ptsAttr = (ps) => ps.map((p) => { const q = L(p); return q[0].toFixed(4) + ',' + q[1].toFixed(4); }).join(' ');

  function wallCorners(w) {
    const [p, q] = w.axis, len = Math.max(dist(p, q), 1e-9), t = Math.max(w.thickness || 0, 0.02) / 2;
    const n = [-(q[1] - p[1]) / len * t, (q[0] - p[0]) / len * t];
    return [[p[0] + n[0], p[1] + n[1]], [q[0] + n[0], q[1] + n[1]], [q[0] - n[0], q[1] - n[1]], [p[0] - n[0], p[1] - n[1]]];
  }
  function openingCorners(o) {
    const w = elements.get(o.wall);
    if (!w || !w.item.axis) return null;
    const [p, q] = w.item.axis, len = Math.max(dist(p, q), 1e-9);
    const u = [(q[0] - p[0]) / len, (q[1] - p[1]) / len], nrm = [-u[1], u[0]];
    const c = [p[0] + u[0] * o.offset, p[1] + u[1] * o.offset];
    const a = (o.width || 0.1) / 2, t = (w.item.thickness || 0.1) / 2 + 0.04;
    return [[-a, -t], [a, -t], [a, t], [-a, t]].map(([x, y]) => [c[0] + u[0] * x + nrm[0] * y, c[1] + u[1] * x + nrm[1] * y]);
  }
  const tag = (node, id) => { node.dataset.id = id; elements.get(id).nodes.push(node); return node; };

  (model.spaces || []).forEach((s, k) => {
    const low = typeof s.reliability === 'number' && s.reliability < 0.95;
    gRooms.append(tag(sv('polygon', { points: ptsAttr(s.polygon), fill: ROOM_FILLS[k % ROOM_FILLS.length], class: 'room' + (low ? ' unreliable' : '') }), s.id));
  });
  // What the check without a reference doubts: the floor the scan saw in no room (cells), and
  // the walls it barely shows.
  const doubts = meta.doubts || null;
  if (doubts) {
    const g = doubts.uncovered_cell || 0.25;
    (doubts.uncovered || []).forEach((c) => {
      gDoubt.append(sv('polygon', { points: ptsAttr([[c[0] - g / 2, c[1] - g / 2], [c[0] + g / 2, c[1] - g / 2], [c[0] + g / 2, c[1] + g / 2], [c[0] - g / 2, c[1] + g / 2]]), class: 'uncovered' }));
    });
  }
  const weakWalls = new Set(((doubts && doubts.weak_walls) || []).map((w) => w.wall));
  const wallNodes = [];
  (model.walls || []).forEach((w) => {
    const ev = w.evidence || {};
    const assumed = ev.thickness_source === 'assumed' || ev.height_source === 'assumed';
    const node = tag(sv('polygon', { points: ptsAttr(wallCorners(w)), class: 'wall ' + (w.kind || '') + (assumed ? ' assumed' : '') + (weakWalls.has(w.id) ? ' weak' : '') }), w.id);
    wallNodes.push([w.id, node]);
    gWalls.append(node);
  });
  (model.openings || []).forEach((o) => {
    const c = openingCorners(o);
    if (c) gOpen.append(tag(sv('polygon', { points: ptsAttr(c), class: 'opening ' + (o.type || '') }), o.id));
  });
  // Any other kind with a polygon (slabs, storeys' outlines, ...): an outline.
  for (const [kind, items] of collections) {
    if (kind === 'spaces') continue;
    items.forEach((it) => {
      if (typeof it.id === 'string' && elements.get(it.id).item === it && isPointList(it.polygon)) {
        gOther.append(tag(sv('polygon', { points: ptsAttr(it.polygon), class: 'other' }), it.id));
      }
    });
  }
  const matchedRef = new Set(((meta.accuracy || {}).walls || []).map((m) => m.reference));
  if (reference) {
    (reference.walls || []).forEach((w) => {
      const missed = meta.accuracy && !matchedRef.has(w.id);
      gRef.append(sv('polygon', { points: ptsAttr(wallCorners(w)), class: 'ref' + (missed ? ' missed' : '') }));
    });
  }
  function paintWalls() {
    for (const [id, node] of wallNodes) {
      const c = wallColour(id);
      if (c) { node.style.fill = c; node.style.fillOpacity = '0.5'; } else { node.style.fill = ''; node.style.fillOpacity = ''; }
    }
    gRooms.style.display = layers.rooms ? '' : 'none';
    gWalls.style.display = layers.walls ? '' : 'none';
    gOpen.style.display = layers.openings ? '' : 'none';
    gRef.style.display = layers.reference ? '' : 'none';
    gLabels.style.display = layers.labels ? '' : 'none';
    legend();
  }

  // Room labels at the point deepest inside the polygon (centroids fall outside L shapes).
  function labelPoint(poly) {
    const q = poly.map(L);
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    q.forEach(([x, y]) => { x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y); });
    const inside = (x, y) => {
      let c = false;
      for (let i = 0, j = q.length - 1; i < q.length; j = i++) {
        if ((q[i][1] > y) !== (q[j][1] > y) && x < (q[j][0] - q[i][0]) * (y - q[i][1]) / (q[j][1] - q[i][1]) + q[i][0]) c = !c;
      }
      return c;
    };
    const edgeDist = (x, y) => {
      let d = Infinity;
      for (let i = 0, j = q.length - 1; i < q.length; j = i++) {
        const [ax, ay] = q[j], [bx, by] = q[i], dx = bx - ax, dy = by - ay;
        const t = Math.max(0, Math.min(1, ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy || 1)));
        d = Math.min(d, Math.hypot(ax + t * dx - x, ay + t * dy - y));
      }
      return d;
    };
    let best = [(x0 + x1) / 2, (y0 + y1) / 2], bd = -1;
    const N = 16;
    for (let i = 0; i <= N; i++) for (let j = 0; j <= N; j++) {
      const x = x0 + (x1 - x0) * i / N, y = y0 + (y1 - y0) * j / N;
      if (!inside(x, y)) continue;
      const d = edgeDist(x, y);
      if (d > bd) { bd = d; best = [x, y]; }
    }
    return best;
  }
  const labelNodes = [];
  (model.spaces || []).forEach((s) => {
    const t = sv('text', { class: 'room-label', 'text-anchor': 'middle' });
    const l1 = sv('tspan', { x: 0, dy: 0 }); l1.textContent = String(s.source_label);
    const l2 = sv('tspan', { x: 0, dy: '1.2em', class: 'area' }); l2.textContent = (s.area || 0).toFixed(1) + ' m²';
    t.append(l1, l2);
    gLabels.append(t);
    labelNodes.push({ node: t, at: labelPoint(s.polygon), min: 0, tspans: [l1, l2] });
  });
  (model.walls || []).forEach((w) => {
    const t = sv('text', { class: 'wall-label', 'text-anchor': 'middle', 'dominant-baseline': 'middle' });
    t.textContent = w.id;
    gLabels.append(t);
    const m = L([(w.axis[0][0] + w.axis[1][0]) / 2, (w.axis[0][1] + w.axis[1][1]) / 2]);
    labelNodes.push({ node: t, at: m, min: 18, wall: w });
  });
  (model.openings || []).forEach((o) => {
    const c = openingCorners(o);
    if (!c) return;
    const t = sv('text', { class: 'opening-label', 'text-anchor': 'middle' });
    t.textContent = o.id;
    gLabels.append(t);
    const m = L([(c[0][0] + c[2][0]) / 2, (c[0][1] + c[2][1]) / 2]);
    labelNodes.push({ node: t, at: m, min: 45, dy: -8 });
  });

  const ctx = canvas.getContext('2d');
  let frame = 0;
  function redraw() {
    if (frame) return;
    frame = requestAnimationFrame(() => { frame = 0; draw(); });
  }
  function draw() {
    const dpr = window.devicePixelRatio || 1;
    view.w = plan.clientWidth; view.h = plan.clientHeight;
    const W = Math.max(1, Math.round(view.w * dpr)), H = Math.max(1, Math.round(view.h * dpr));
    if (canvas.width !== W || canvas.height !== H) { canvas.width = W; canvas.height = H; }
    const m = [view.s, 0, 0, -view.s, view.w / 2 - view.cx * view.s, view.h / 2 + view.cy * view.s];
    const matrix = 'matrix(' + m.map((v) => v.toFixed(6)).join(' ') + ')';
    world.setAttribute('transform', matrix);
    under.setAttribute('transform', matrix);
    // Points, written straight into the pixels (a few milliseconds for 200 000 points); each
    // hit on a pixel makes it more opaque. One transform for both layers: the points go
    // through the walls' own screen matrix (the SVG's, as the browser lays it out), then into
    // the canvas's pixels by the canvas's own box, so that no difference between the two
    // elements' sizes, scaling or rounding can move the points off the plan.
    const M = world.getScreenCTM(), cr = canvas.getBoundingClientRect();
    const img = ctx.createImageData(W, H), d = img.data;
    const cols = P.names.map((name) => {
      const c = CLASS_COLOURS[name] || '#777';
      return layers.classes[name] ? [parseInt(c.slice(1, 3), 16), parseInt(c.slice(3, 5), 16), parseInt(c.slice(5, 7), 16)] : null;
    });
    const size = view.s * dpr > 120 ? 2 : 1;
    const kx = cr.width > 0 ? W / cr.width : 0, ky = cr.height > 0 ? H / cr.height : 0;
    // Canvas pixels of local (x, y): [xa x + xc y + xe, yb x + yd y + yf].
    const xa = M ? M.a * kx : 0, xc = M ? M.c * kx : 0, xe = M ? (M.e - cr.left) * kx : 0;
    const yb = M ? M.b * ky : 0, yd = M ? M.d * ky : 0, yf = M ? (M.f - cr.top) * ky : 0;
    for (let i = 0; M && kx && ky && i < P.n; i++) {
      const c = cols[P.cls[i]];
      if (!c) continue;
      const x = P.x[i], y = P.y[i];
      const px = Math.floor(xa * x + xc * y + xe), py = Math.floor(yb * x + yd * y + yf);
      if (px < 0 || py < 0 || px >= W - 1 || py >= H - 1) continue;
      for (let dy = 0; dy < size; dy++) for (let dx = 0; dx < size; dx++) {
        const k = ((py + dy) * W + px + dx) * 4;
        d[k] = c[0]; d[k + 1] = c[1]; d[k + 2] = c[2]; d[k + 3] = Math.min(255, d[k + 3] + 150);
      }
    }
    ctx.putImageData(img, 0, 0);
    for (const l of labelNodes) {
      const [x, y] = toScreen(l.at);
      let show = view.s >= l.min;
      if (l.wall) show = show && wallLength(l.wall) * view.s > 28;
      l.node.style.display = show ? '' : 'none';
      if (!show) continue;
      if (l.tspans) {
        l.node.setAttribute('transform', 'translate(' + x.toFixed(1) + ',' + (y - 4).toFixed(1) + ')');
        l.tspans[1].style.display = view.s > 14 ? '' : 'none';
      } else {
        l.node.setAttribute('x', x.toFixed(1));
        l.node.setAttribute('y', (y + (l.dy || 0)).toFixed(1));
      }
    }
    scalebar();
  }
  function scalebar() {
    const target = 110 / view.s;
    const p = Math.pow(10, Math.floor(Math.log10(target)));
    const len = [1, 2, 5, 10].map((k) => k * p).filter((v) => v <= target).pop() || p;
    const bar = $('scalebar');
    bar.firstChild.style.width = (len * view.s).toFixed(1) + 'px';
    bar.lastChild.textContent = (len >= 1 ? len : len.toFixed(2)) + ' m';
  }
  function fit(b, pad) {
    view.w = plan.clientWidth || 800; view.h = plan.clientHeight || 600;
    const w = Math.max(b.x1 - b.x0, 0.5), hh = Math.max(b.y1 - b.y0, 0.5);
    view.cx = (b.x0 + b.x1) / 2; view.cy = (b.y0 + b.y1) / 2;
    view.s = Math.min((view.w - 2 * pad) / w, (view.h - 2 * pad) / hh);
    view.s = Math.max(0.5, Math.min(view.s, 400));
    redraw();
  }
  function zoomAt(f, x, y) {
    const before = toLocal(x, y);
    view.s = Math.max(0.5, Math.min(view.s * f, 2000));
    const after = toLocal(x, y);
    view.cx += before[0] - after[0]; view.cy += before[1] - after[1];
    redraw();
  }
  function elementBounds(ids) {
    const b = { x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity };
    for (const id of ids) {
      const e = elements.get(id);
      if (!e) continue;
      const it = e.item;
      const ps = it.polygon || (it.axis ? wallCorners(it) : null) || (e.kind === 'openings' ? openingCorners(it) : null) || [];
      ps.map(L).forEach(([x, y]) => { b.x0 = Math.min(b.x0, x); b.y0 = Math.min(b.y0, y); b.x1 = Math.max(b.x1, x); b.y1 = Math.max(b.y1, y); });
    }
    return isFinite(b.x0) ? b : null;
  }
  function reveal(ids) {
    const b = elementBounds(ids);
    if (!b) return;
    const [x0, y0] = toScreen([b.x0, b.y1]), [x1, y1] = toScreen([b.x1, b.y0]);
    if (x0 < 0 || y0 < 0 || x1 > view.w || y1 > view.h) {
      const pad = 3;
      fit({ x0: b.x0 - pad, y0: b.y0 - pad, x1: b.x1 + pad, y1: b.y1 + pad }, 40);
    }
  }

  // Pan, zoom, hover and click.
  let drag = null;
  plan.addEventListener('pointerdown', (ev) => {
    if (ev.button !== 0) return;
    drag = { x: ev.clientX, y: ev.clientY, cx: view.cx, cy: view.cy, moved: false, target: ev.target };
    plan.setPointerCapture(ev.pointerId);
  });
  plan.addEventListener('pointermove', (ev) => {
    const r = plan.getBoundingClientRect();
    const p = toLocal(ev.clientX - r.left, ev.clientY - r.top);
    $('cursor').textContent = 'x ' + (p[0] + O[0]).toFixed(2) + '   y ' + (p[1] + O[1]).toFixed(2);
    if (drag) {
      const dx = ev.clientX - drag.x, dy = ev.clientY - drag.y;
      if (Math.abs(dx) + Math.abs(dy) > 3) { drag.moved = true; plan.classList.add('dragging'); hideTip(); }
      if (drag.moved) { view.cx = drag.cx - dx / view.s; view.cy = drag.cy + dy / view.s; redraw(); }
      return;
    }
    const id = ev.target.dataset && ev.target.dataset.id;
    if (id) showTip(id, ev.clientX - r.left, ev.clientY - r.top); else hideTip();
  });
  plan.addEventListener('pointerup', () => {
    if (drag && !drag.moved) {
      const id = drag.target.dataset && drag.target.dataset.id;
      select(id || null);
    }
    drag = null;
    plan.classList.remove('dragging');
  });
  plan.addEventListener('pointerleave', hideTip);
  plan.addEventListener('wheel', (ev) => {
    ev.preventDefault();
    const r = plan.getBoundingClientRect();
    zoomAt(Math.exp(-ev.deltaY * 0.0015), ev.clientX - r.left, ev.clientY - r.top);
  }, { passive: false });
  plan.addEventListener('dblclick', (ev) => {
    const r = plan.getBoundingClientRect();
    zoomAt(2, ev.clientX - r.left, ev.clientY - r.top);
  });
  $('zoom-in').onclick = () => zoomAt(1.5, view.w / 2, view.h / 2);
  $('zoom-out').onclick = () => zoomAt(1 / 1.5, view.w / 2, view.h / 2);
  $('zoom-fit').onclick = () => { fit(bounds, 30); window.dispatchEvent(new Event('sw-fit')); };
  new ResizeObserver(() => redraw()).observe(plan);

  // ---- tooltip ------------------------------------------------------------------------------
  const tip = $('tooltip');
  function brief(id) {
    const e = elements.get(id), it = e.item, out = [];
    const kv = (k, v) => out.push(h('div', {}, h('span', { class: 'k', text: k + ' ' }), v));
    if (e.kind === 'walls') {
      kv('thickness', h('b', { text: withUnit(it.thickness, 'm') }));
      kv('length', withUnit(wallLength(it), 'm') + ' · height ' + withUnit(it.height, 'm'));
      if (it.evidence) kv('evidence', it.evidence.thickness_source + ', ' + group3(it.evidence.points) + ' points, residual ' + withUnit(it.evidence.residual, 'm'));
      if (misfit) kv('misfit', misfit[id] ? withUnit(misfit[id].worst, 'm') + ' (vs ' + misfit[id].reference + ')' : 'no reference wall');
    } else if (e.kind === 'spaces') {
      kv('area', h('b', { text: withUnit(it.area, 'm²') }));
      kv('height', withUnit(it.height, 'm'));
      if (it.reliability != null) kv('reliability', withUnit(it.reliability, '%'));
    } else if (e.kind === 'openings') {
      kv('width', h('b', { text: withUnit(it.width, 'm') }));
      kv('height', withUnit(it.height, 'm') + ' · sill ' + withUnit(it.sill, 'm'));
      kv('in', it.wall);
    } else {
      Object.entries(it).filter(([, v]) => typeof v !== 'object').slice(0, 4).forEach(([k, v]) => kv(human(k), withUnit(v, unitOf([k]))));
    }
    if (warningsOf.has(id)) out.push(h('div', { text: '⚠ named in ' + warningsOf.get(id).length + ' warning(s)' }));
    return [h('div', {}, h('b', { text: id }), ' ', kindName(e.kind), e.kind === 'spaces' ? ' ' + it.source_label : it.kind ? ' · ' + it.kind : it.type ? ' · ' + it.type : ''), out];
  }
  function showTip(id, x, y) {
    tip.replaceChildren(...brief(id).flat());
    tip.hidden = false;
    const w = tip.offsetWidth, hh = tip.offsetHeight;
    tip.style.left = Math.min(x + 14, view.w - w - 6) + 'px';
    tip.style.top = (y + 16 + hh > view.h ? y - hh - 10 : y + 16) + 'px';
    hover(id);
  }
  function hideTip() { tip.hidden = true; hover(null); }
  let hovered = null;
  function hover(id) {
    if (hovered === id) return;
    if (hovered && elements.has(hovered)) elements.get(hovered).rows.forEach((r) => r.classList.remove('hov'));
    hovered = id;
  }

  // ---- selection and the inspector ----------------------------------------------------------
  let selected = null;
  // Selected and flagged elements: their rows marked, and their outlines drawn again on top
  // of everything (rooms lie under the points and walls).
  function mark(ids, cls) {
    document.querySelectorAll('.' + cls).forEach((n) => (n.parentNode === gHi ? n.remove() : n.classList.remove(cls)));
    for (const id of ids) {
      const e = elements.get(id);
      if (!e) continue;
      e.rows.forEach((n) => n.classList.add(cls));
      e.nodes.forEach((n) => gHi.append(sv('polygon', { points: n.getAttribute('points'), class: 'hi ' + cls })));
    }
  }
  function select(id, opts) {
    if (id && !elements.has(id)) id = null;
    selected = id;
    mark(id ? [id] : [], 'sel');
    inspector();
    if (id && opts && opts.reveal) reveal([id]);
    window.dispatchEvent(new CustomEvent('sw-select', { detail: id }));
  }
  function link(id) {
    if (!elements.has(id)) return document.createTextNode(String(id));
    return h('span', { class: 'ref-link', text: id, title: kindName(elements.get(id).kind) + ' ' + id, onclick: (ev) => { ev.stopPropagation(); select(id, { reveal: true }); } });
  }
  function value(path, v) {
    const k = path[path.length - 1];
    if (v == null) return '';
    if (typeof v === 'string') {
      if (elements.has(v) && k !== 'id') return link(v);
      if (['measured', 'assumed', 'interior', 'exterior', 'door', 'window'].includes(v)) return h('span', { class: 'badge ' + v, text: v });
      return v;
    }
    if (typeof v === 'boolean') return v ? 'yes' : 'no';
    if (typeof v === 'number') {
      const u = unitOf(path), t = withUnit(v, u);
      if (k === 'reliability' && v < 0.95) return h('span', { class: 'low', text: t, title: 'below 95 %' });
      return t;
    }
    if (isPoint(v)) return '(' + v.map((x) => x.toFixed(3)).join(', ') + ')';
    if (isPointList(v)) return v.length === 2 ? value(path, v[0]) + ' → ' + value(path, v[1]) : v.length + ' vertices';
    if (Array.isArray(v)) {
      const out = [];
      v.forEach((x, i) => { if (i) out.push(', '); out.push(typeof x === 'object' ? JSON.stringify(x) : value(path, x)); });
      return h('span', {}, out);
    }
    return JSON.stringify(v);
  }
  function kvTable(obj, derived) {
    const t = h('table', { class: 'kv' });
    const nested = [];
    for (const [k, v] of ordered([...(derived || []), ...Object.entries(obj)])) {
      if (k === 'id') continue;
      if (v && typeof v === 'object' && !Array.isArray(v)) { nested.push([k, v]); continue; }
      if (isPointList(v) && v.length > 2) continue; // polygons: listed below
      const big = ['thickness', 'area', 'width'].includes(k);
      t.append(h('tr', {}, h('th', { text: human(k) }), h('td', { class: big ? 'big' : null }, value([k], v))));
    }
    const out = [t];
    for (const [k, v] of nested) {
      out.push(h('h3', { text: human(k) }));
      const sub = h('table', { class: 'kv' });
      for (const [k2, v2] of ordered(Object.entries(v))) sub.append(h('tr', {}, h('th', { text: human(k2) }), h('td', {}, typeof v2 === 'object' && v2 ? JSON.stringify(v2) : value([k, k2], v2))));
      out.push(sub);
    }
    return out;
  }
  function inspector() {
    const box = $('inspector');
    if (!selected) {
      const n = (k) => (model[k] || []).length;
      box.replaceChildren(
        h('h2', { text: 'Inspector' }),
        h('p', { class: 'hint', text: 'Click a wall, room or opening on the plan, in the 3D view or in a table to see its parameters and their evidence. Drag to pan, scroll to zoom.' }),
        h('table', { class: 'kv' },
          h('tr', {}, h('th', { text: 'rooms' }), h('td', { text: n('spaces') })),
          h('tr', {}, h('th', { text: 'walls' }), h('td', { text: n('walls') })),
          h('tr', {}, h('th', { text: 'openings' }), h('td', { text: n('openings') })),
          pm.count ? h('tr', {}, h('th', { text: 'points shown' }), h('td', { text: group3(pm.count) + ' of ' + group3(pm.total) + ' (evenly thinned)' })) : null,
          h('tr', {}, h('th', { text: 'local origin' }), h('td', { text: '(' + O.join(', ') + ')' })),
          h('tr', {}, h('th', { text: 'schema' }), h('td', { text: model.schema || '' })),
        ));
      return;
    }
    const e = elements.get(selected), it = e.item;
    const derived = [];
    if (it.axis) derived.push(['length', wallLength(it)]);
    const parts = [
      h('div', { class: 'kind', text: kindName(e.kind) }),
      h('div', { class: 'title' }, selected, e.kind === 'spaces' ? h('small', { text: 'label ' + it.source_label }) : null),
      kvTable(it, derived),
    ];
    if (misfit && e.kind === 'walls') {
      parts.push(h('h3', { text: 'misfit against the reference' }));
      const m = misfit[selected];
      if (!m) parts.push(h('p', { class: 'low', text: 'no reference wall matched this wall' }));
      else parts.push(h('table', { class: 'kv' },
        h('tr', {}, h('th', { text: 'reference wall' }), h('td', { text: m.reference })),
        ['length', 'thickness', 'height'].map((k) => h('tr', {}, h('th', { text: '|Δ| ' + k }), h('td', { style: 'color:' + misfitColour(m[k]) + ';font-weight:600', text: withUnit(m[k], 'm') })))));
    }
    const refs = referrers.get(selected);
    if (refs && refs.size) {
      parts.push(h('h3', { text: 'referred to by' }));
      const byKind = new Map();
      for (const r of refs) { const k = elements.get(r).kind; if (!byKind.has(k)) byKind.set(k, []); byKind.get(k).push(r); }
      const t = h('table', { class: 'kv' });
      for (const [k, ids] of byKind) t.append(h('tr', {}, h('th', { text: k }), h('td', {}, ids.map((r, i) => [i ? ', ' : '', link(r)]))));
      parts.push(t);
    }
    for (const [k, list] of Object.entries(model)) {
      if (!Array.isArray(list) || collections.some(([c]) => c === k && list.every((x) => typeof x.id === 'string'))) continue;
      const hits = list.filter((x) => x && typeof x === 'object' && JSON.stringify(x).includes('"' + selected + '"'));
      if (hits.length && !Array.isArray(hits[0])) {
        parts.push(h('h3', { text: human(k) }));
        hits.forEach((x) => parts.push(kvTable(x)));
      }
    }
    if (warningsOf.has(selected)) {
      parts.push(h('h3', { text: 'warnings' }));
      parts.push(h('ol', {}, warningsOf.get(selected).map((i) => h('li', { text: meta.warnings[i].text }))));
    }
    const poly = it.polygon || it.axis;
    if (isPointList(poly)) {
      parts.push(h('details', {}, h('summary', { text: (it.polygon ? 'polygon' : 'axis') + ' (' + poly.length + ' points, world coordinates)' }),
        h('table', { class: 'kv' }, poly.map((p, i) => h('tr', {}, h('th', { text: i + 1 }), h('td', { text: p.map((x) => x.toFixed(3)).join(', ') }))))));
    }
    box.replaceChildren(...parts.flat());
  }

  // ---- warnings ----------------------------------------------------------------------------
  let warnOn = null; // the warning clicked, whose elements stay outlined
  function unflag() {
    warnOn = null;
    $('warnings').querySelectorAll('li.on').forEach((x) => x.classList.remove('on'));
    mark([], 'flag');
  }
  function warnings() {
    const box = $('warnings'), ws = meta.warnings || [];
    const title = h('h2', {}, 'Warnings', h('span', { class: 'count', text: ws.length }));
    if (!ws.length) { box.replaceChildren(title, h('p', { class: 'none', text: 'No warnings.' })); return; }
    const items = ws.map((w, i) => {
      const li = h('li', { title: w.elements.length ? 'Click to show ' + w.elements.join(', ') + ' on the plan' : '' }, w.text,
        w.elements.length ? h('div', {}, w.elements.map((id, k) => [k ? ' ' : '', link(id)])) : null);
      li.addEventListener('click', () => {
        const again = warnOn === i;
        unflag();
        if (again) return;
        warnOn = i; li.classList.add('on');
        mark(w.elements, 'flag');
        if (w.elements.length) { reveal(w.elements); window.dispatchEvent(new CustomEvent('sw-flag', { detail: w.elements })); }
      });
      li.addEventListener('mouseenter', () => { if (warnOn === null) mark(w.elements, 'flag'); });
      li.addEventListener('mouseleave', () => { if (warnOn === null) mark([], 'flag'); });
      return li;
    });
    box.replaceChildren(title, h('ol', {}, items));
  }

  // ---- tables ------------------------------------------------------------------------------
  function columns(items) {
    const cols = [], seen = new Set();
    const walk = (o, path) => {
      for (const [k, v] of ordered(Object.entries(o))) {
        const p = [...path, k];
        if (v && typeof v === 'object' && !Array.isArray(v) && path.length === 0) walk(v, p);
        else { const key = p.join('.'); if (!seen.has(key)) { seen.add(key); cols.push(p); } }
      }
    };
    items.forEach((it) => walk(it, []));
    return cols;
  }
  function dataTable(items, opts) {
    opts = opts || {};
    const cols = columns(items).filter((p) => !(opts.skip || []).includes(p.join('.')));
    const extra = opts.extra || [];
    const heads = [...cols.map((p) => {
      const u = unitOf(p);
      return { label: (p.length > 1 ? human(p[0]) + ' ' : '') + human(p[p.length - 1]), unit: u === '%' ? '%' : u, get: (it) => get(it, p), path: p };
    }), ...extra];
    // Derived columns go after the id.
    const order = [...heads.filter((c) => c.path && c.path.join('.') === 'id'), ...extra, ...heads.filter((c) => !extra.includes(c) && !(c.path && c.path.join('.') === 'id'))];
    const numeric = order.map((c) => items.some((it) => typeof c.get(it) === 'number'));
    const thead = h('tr', {}, order.map((c, i) => h('th', { class: numeric[i] ? 'num' : null, title: 'Sort' }, c.label, c.unit ? h('span', { class: 'unit', text: ' (' + c.unit + ')' }) : null)));
    const tbody = h('tbody');
    const rows = items.map((it) => {
      const tr = h('tr', {}, order.map((c, i) => {
        const v = c.get(it);
        let cell;
        if (c.render) cell = c.render(it);
        else if (typeof v === 'number') cell = fmt(v, c.unit || unitOf(c.path || []));
        else cell = value(c.path || [c.label], v);
        return h('td', { class: numeric[i] ? 'num' : null }, cell);
      }));
      const id = typeof it.id === 'string' && elements.has(it.id) && elements.get(it.id).item === it ? it.id : (opts.idOf ? opts.idOf(it) : null);
      if (id && elements.has(id)) {
        tr.dataset.id = id;
        if (typeof it.id === 'string' && warningsOf.has(id)) tr.firstChild.append(h('span', { class: 'warnmark', text: '⚠', title: warningsOf.get(id).length + ' warning(s)' }));
        elements.get(id).rows.push(tr);
        tr.addEventListener('click', () => { select(id, { reveal: true }); $('viewer').scrollIntoView({ block: 'nearest', behavior: 'smooth' }); });
        tr.addEventListener('mouseenter', () => mark([id], 'flag'));
        tr.addEventListener('mouseleave', () => mark([], 'flag'));
      }
      return { tr, it };
    });
    rows.forEach((r) => tbody.append(r.tr));
    let sortBy = -1, dir = 1;
    [...thead.children].forEach((th, i) => th.addEventListener('click', () => {
      dir = sortBy === i ? -dir : 1; sortBy = i;
      const key = (r) => { const v = order[i].get(r.it); return typeof v === 'number' ? v : String(v == null ? '' : typeof v === 'object' ? JSON.stringify(v) : v); };
      const natural = (a, b) => (typeof a === 'number' && typeof b === 'number' ? a - b : String(a).localeCompare(String(b), 'en', { numeric: true }));
      rows.slice().sort((a, b) => dir * natural(key(a), key(b))).forEach((r) => tbody.append(r.tr));
    }));
    return h('table', { class: 'data' }, h('thead', {}, thead), tbody);
  }
  const TITLES = { spaces: 'Rooms', walls: 'Walls', openings: 'Openings', connectivity: 'Connectivity (doors between rooms)', adjacency: 'Adjacency (input labels)' };
  function tables() {
    const box = $('tables');
    const sections = [];
    if (meta.accuracy) sections.push(accuracy());
    // The known lists first, in the order of TITLES; any other list after them.
    const keys = Object.keys(model).filter((k) => Array.isArray(model[k]));
    const known = Object.keys(TITLES).filter((k) => keys.includes(k));
    for (const key of [...known, ...keys.filter((k) => !known.includes(k))]) {
      const list = model[key];
      const title = TITLES[key] || human(key).replace(/^./, (c) => c.toUpperCase());
      const sec = h('section', { id: 'table-' + key }, h('h2', {}, title, h('span', { class: 'count', text: list.length })));
      if (!list.length) { sec.append(h('p', { class: 'hint', text: 'none' })); sections.push(sec); continue; }
      if (list.every((x) => x && typeof x === 'object' && !Array.isArray(x))) {
        const opts = { skip: [] };
        if (key === 'walls') {
          opts.extra = [{ label: 'length', unit: 'm', get: wallLength }];
          if (misfit) opts.extra.push({ label: 'misfit', unit: 'm', get: (w) => (misfit[w.id] ? misfit[w.id].worst : null), render: (w) => misfit[w.id] ? h('span', { style: 'color:' + misfitColour(misfit[w.id].worst) + ';font-weight:600', text: fmt(misfit[w.id].worst, 'm') }) : h('span', { style: 'color:' + UNMATCHED, text: 'unmatched' }) });
        }
        if (key === 'connectivity') opts.idOf = (c) => c.door;
        sec.append(dataTable(list, opts));
      } else {
        sec.append(h('p', {}, list.map((x, i) => [i ? ' · ' : '', Array.isArray(x) ? x.join(' – ') : JSON.stringify(x)])));
      }
      sections.push(sec);
    }
    if (timings.length) sections.push(timingTable());
    box.replaceChildren(...sections);
  }
  function timingTable() {
    const sec = h('section', { id: 'table-timings' }, h('h2', {}, 'Stage timings', h('span', { class: 'count', text: timings.length })));
    if (!timings.length) { sec.append(h('p', { class: 'hint', text: 'not recorded' })); return sec; }
    const total = timings.reduce((a, t) => a + t.seconds, 0), max = Math.max(...timings.map((t) => t.seconds), 1e-9);
    sec.append(h('table', { class: 'data' },
      h('thead', {}, h('tr', {}, h('th', { text: 'stage' }), h('th', { class: 'num', text: 'time (ms)' }), h('th', { text: '' }), h('th', { text: 'what it did' }))),
      h('tbody', {}, timings.map((t) => h('tr', {},
        h('td', { text: t.name }), h('td', { class: 'num', text: (t.seconds * 1e3).toFixed(1) }),
        h('td', { style: 'width:180px' }, h('div', { class: 'timebar', style: 'width:' + (100 * t.seconds / max).toFixed(1) + '%' })),
        h('td', { text: t.note, style: 'white-space:normal' }))),
        h('tr', {}, h('td', {}, h('b', { text: 'total' })), h('td', { class: 'num' }, h('b', { text: (total * 1e3).toFixed(1) })), h('td'), h('td')))));
    return sec;
  }
  function accuracy() {
    const a = meta.accuracy;
    const sec = h('section', { id: 'table-accuracy' }, h('h2', {}, 'Accuracy against the reference'));
    const figure = (v, l, u) => h('div', {}, h('div', { class: 'v', text: typeof v === 'number' ? withUnit(v, u) : v }), h('div', { class: 'l', text: l }));
    sec.append(h('div', { class: 'fig' },
      figure(a.length_error, 'mean |Δ length| (thesis 0.13 m)', 'm'),
      figure(a.thickness_error, 'mean |Δ thickness| (thesis 0.08 m)', 'm'),
      figure(a.height_error, 'mean |Δ height| (thesis 0.07 m)', 'm'),
      figure(a.walls_matched + ' / ' + a.walls_reference, 'reference walls matched (' + a.walls_model + ' in the model)'),
      figure(a.room_iou_mean, 'mean room IoU (' + a.rooms_matched + ' / ' + a.rooms_reference + ' rooms)', '%'),
    ));
    // Wall axes within 5, 10 and 20 cm (ISPRS indoor benchmark), as a small matrix.
    const shown = new Set(['length_error', 'thickness_error', 'height_error', 'walls_matched', 'walls_reference', 'walls_model', 'room_iou_mean', 'rooms_matched', 'rooms_reference']);
    const bands = ['5cm', '10cm', '20cm'];
    if (bands.every((b) => typeof a['completeness_' + b] === 'number')) {
      sec.append(h('h3', { text: 'wall axes: share of length within' }), h('table', { class: 'data', style: 'width:auto' },
        h('thead', {}, h('tr', {}, h('th', { text: '' }), bands.map((b) => h('th', { class: 'num', text: b.replace('cm', ' cm') })))),
        h('tbody', {}, ['completeness', 'correctness'].map((k) => h('tr', {}, h('td', { text: k + (k === 'completeness' ? ' (of the reference)' : ' (of the model)') }),
          bands.map((b) => { shown.add(k + '_' + b); return h('td', { class: 'num', text: withUnit(a[k + '_' + b], '%') }); }))))));
    }
    // Every other scalar figure, including ones this page does not know yet.
    const rest = Object.entries(a).filter(([k, v]) => !shown.has(k) && (v === null || typeof v !== 'object'));
    sec.append(h('h3', { text: 'other figures' }), h('div', { class: 'figs' }, rest.map(([k, v]) =>
      h('div', {}, h('span', { class: 'l', text: human(k) }), h('span', { class: 'v', text: v == null ? '—' : withUnit(v, unitOf([k])) })))));
    for (const [k, v] of Object.entries(a)) {
      if (!Array.isArray(v) || !v.length) continue;
      sec.append(h('h3', { text: k === 'walls' ? 'walls: reference against model' : k === 'rooms' ? 'rooms: IoU per reference room' : human(k) }));
      const opts = {};
      if (k === 'walls') opts.idOf = (m) => m.model[0];
      if (k === 'rooms') opts.idOf = (r) => { const s = (model.spaces || []).find((s) => String(s.source_label) === String(r.label)); return s && s.id; };
      sec.append(dataTable(v, opts));
    }
    return sec;
  }

  // ---- layers, legend, summary, footer --------------------------------------------------------
  function layerControls() {
    const box = $('layers');
    const toggle = (label, on, set, swatch) => h('label', {}, h('input', { type: 'checkbox', checked: on, onchange: (ev) => { set(ev.target.checked); changed(); } }), swatch ? h('span', { class: 'swatch', style: 'background:' + swatch }) : null, label);
    const parts = [
      toggle('rooms', layers.rooms, (v) => (layers.rooms = v)),
      toggle('walls', layers.walls, (v) => (layers.walls = v)),
      toggle('openings', layers.openings, (v) => (layers.openings = v)),
      toggle('labels', layers.labels, (v) => (layers.labels = v)),
    ];
    if (reference) parts.push(toggle('reference', layers.reference, (v) => (layers.reference = v), '#0b8a6d'));
    if (misfit) parts.push(toggle('misfit colours', layers.misfit, (v) => (layers.misfit = v)));
    const names = Object.keys(layers.classes);
    if (names.length) {
      parts.push(h('span', { class: 'sep' }));
      names.forEach((name) => {
        const k = P.names.indexOf(name);
        parts.push(toggle(name + ' ' + group3(classCounts.get(k) || 0), layers.classes[name], (v) => (layers.classes[name] = v), CLASS_COLOURS[name]));
      });
    }
    box.replaceChildren(...parts);
  }
  function changed() { paintWalls(); redraw(); window.dispatchEvent(new Event('sw-layers')); }
  function legend() {
    const box = $('legend');
    const rows = [];
    if (layers.misfit && misfit) {
      rows.push(h('div', {}, h('b', { text: 'wall misfit' }), ' (worst |Δ| of length, thickness, height)'));
      rows.push(h('div', { class: 'bar', style: 'background:linear-gradient(90deg,' + [0, 0.02, 0.035, 0.05, 0.075, 0.1].map((v) => misfitColour(v) + ' ' + (v * 1000).toFixed(0) + '%').join(',') + ')' }));
      rows.push(h('div', { class: 'ticks' }, h('span', { text: '0' }), h('span', { text: '5 cm' }), h('span', { text: '≥10 cm' })));
      rows.push(h('div', { class: 'row' }, h('span', { class: 'swatch', style: 'display:inline-block;width:10px;height:10px;background:' + UNMATCHED }), 'no reference wall'));
      if (reference) rows.push(h('div', { class: 'row' }, h('span', { style: 'color:#c62f2f;font-weight:700', text: '- - -' }), 'reference wall missed'));
    }
    if ((model.walls || []).some((w) => w.evidence && (w.evidence.thickness_source === 'assumed' || w.evidence.height_source === 'assumed'))) {
      rows.push(h('div', { class: 'row' }, h('span', { style: 'color:#c77700;font-weight:700', text: '- - -' }), 'wall: thickness or height assumed'));
    }
    if ((model.spaces || []).some((s) => s.reliability < 0.95)) rows.push(h('div', { class: 'row' }, h('span', { style: 'color:#c62f2f;font-weight:700', text: '- - -' }), 'room: reliability below 95 %'));
    if (doubts && (doubts.uncovered || []).length) {
      const share = typeof doubts.floor_outside === 'number' ? ' (' + (100 * doubts.floor_outside).toFixed(1) + ' % of the floor points)' : '';
      rows.push(h('div', { class: 'row' }, h('span', { class: 'swatch', style: 'display:inline-block;width:10px;height:10px;background:#c62f2f;opacity:0.45' }), 'floor the scan saw in no room' + share));
    }
    if (weakWalls.size) rows.push(h('div', { class: 'row' }, h('span', { style: 'color:#c62f2f;font-weight:700', text: '- - -' }), 'wall: points over less than half its length'));
    if ((model.openings || []).length) rows.push(h('div', { class: 'row' }, h('span', { class: 'swatch', style: 'display:inline-block;width:10px;height:10px;background:#e0912b' }), 'door ', h('span', { class: 'swatch', style: 'display:inline-block;width:10px;height:10px;background:#2f93d6' }), 'window'));
    box.replaceChildren(...rows);
  }
  function summary() {
    const walls = model.walls || [], ops = model.openings || [];
    const ext = walls.filter((w) => w.kind === 'exterior').length;
    const doors = ops.filter((o) => o.type === 'door').length;
    const total = timings.reduce((a, t) => a + t.seconds, 0);
    const assumed = walls.filter((w) => w.evidence && w.evidence.thickness_source === 'assumed').length;
    const chip = (cls, ...kids) => h('span', { class: 'chip ' + (cls || '') }, kids);
    const out = [
      chip('', h('b', { text: (model.spaces || []).length }), ' rooms'),
      chip('', h('b', { text: walls.length }), ' walls (' + ext + ' exterior)'),
      chip('', ops.length ? [h('b', { text: ops.length }), ' openings (' + doors + ' doors)'] : 'no openings'),
    ];
    if (pm.total) out.push(chip('', h('b', { text: group3(pm.count) }), ' / ' + group3(pm.total) + ' points'));
    if (assumed) out.push(chip('warn', h('b', { text: assumed }), ' thickness assumed'));
    const nw = (meta.warnings || []).length;
    out.push(chip(nw ? 'warn' : 'ok', h('b', { text: nw }), ' warnings'));
    if (timings.length) out.push(chip('', h('b', { text: total.toFixed(2) + ' s' })));
    if (meta.accuracy) {
      const a = meta.accuracy;
      out.push(chip('ok', 'mean |Δ| length ', h('b', { text: a.length_error.toFixed(3) }), ' · thickness ', h('b', { text: a.thickness_error.toFixed(3) }), ' · height ', h('b', { text: a.height_error.toFixed(3) }), ' m'));
    }
    $('summary').replaceChildren(...out);
    const lic = $('three-license');
    $('footer').replaceChildren(
      h('div', { text: (meta.generator || 'spacewise') + ' · schema ' + (model.schema || '') + ' · coordinates in metres in the model\'s world frame (drawn relative to ' + O.join(', ') + ') · self-contained: this page loads nothing from the network' }),
      h('details', {}, h('summary', { text: '3D view: three.js ' + (meta.three || '') + ', embedded under the MIT licence' }), h('pre', { text: lic ? lic.textContent : '' })));
  }

  // ---- tabs ---------------------------------------------------------------------------------
  function tab(which) {
    const is3d = which === '3d';
    $('tab-plan').classList.toggle('on', !is3d);
    $('tab-3d').classList.toggle('on', is3d);
    $('plan').hidden = is3d;
    $('view3d').hidden = !is3d;
    for (const b of ['zoom-in', 'zoom-out']) $(b).style.visibility = is3d ? 'hidden' : '';
    if (is3d) window.dispatchEvent(new Event('sw-show3d')); else redraw();
  }
  document.addEventListener('keydown', (ev) => { if (ev.key === 'Escape') { select(null); unflag(); } });
  $('tab-plan').onclick = () => tab('plan');
  $('tab-3d').onclick = () => tab('3d');

  // For the 3D view (a module script that runs after this one).
  window.SW = { model, meta, reference, elements, layers, points: P, origin: O, bounds, select, get selected() { return selected; }, wallColour, misfitColour, classColours: CLASS_COLOURS, roomFills: ROOM_FILLS };

  summary();
  layerControls();
  warnings();
  tables();
  inspector();
  paintWalls();
  fit(bounds, 30);
  draw();
  // Ready once the first frame is painted (the browser test and the benchmark wait for this).
  requestAnimationFrame(() => setTimeout(() => {
    document.documentElement.dataset.readyMs = performance.now().toFixed(0);
    document.documentElement.dataset.ready = 'plan';
  }, 0));
})();
