// The replay page's player (docs/replay.md): decodes the inline arrays, draws each panel's arena and robot at
// the current frame, fills its step panel, and plays the frames in step across panels.
// window.eviteReplay holds the page's state, which the browser tests read back.
"use strict";
(function () {
  const CANVAS = 440;  // CSS px, square
  const MARGIN = 30;   // CSS px around the arena, for the grid's labels
  const IR_BAR = 30;   // CSS px, the width of a reading's bar and of its value under it
  const data = JSON.parse(document.getElementById("evite-data").textContent);
  const robot = data.robot;
  const state = {
    ready: false, error: null, frame: 0, frames: data.steps + 1, playing: false, speed: 10, showVisits: true,
    panels: [],
  };
  window.eviteReplay = state;

  // ---------------------------------------------------------------- decoding

  const TYPES = { uint16: Uint16Array, int16: Int16Array, int32: Int32Array };

  async function inflate(b64) {
    const bin = atob(b64);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
    return new Response(stream).arrayBuffer();
  }

  // an array of the page: {v: values, width: values per row}; real values are lo + q * step
  async function decode(spec) {
    const buffer = await inflate(spec.data);
    const raw = new TYPES[spec.dtype](buffer);
    const width = spec.shape.length > 1 ? spec.shape[spec.shape.length - 1] : 1;
    if (spec.lo === undefined) return { v: raw, width: width };
    const v = new Float64Array(raw.length);
    for (let i = 0; i < raw.length; ++i) v[i] = spec.lo + raw[i] * spec.step;
    return { v: v, width: width };
  }

  function row(a, t) { return a.v.subarray(t * a.width, (t + 1) * a.width); }

  // ---------------------------------------------------------------- geometry

  // the view of an arena: metres to canvas px, y up, the arena's bounds centred
  function makeView(bounds) {
    const [x0, y0, x1, y1] = bounds;
    const scale = Math.min((CANVAS - 2 * MARGIN) / (x1 - x0), (CANVAS - 2 * MARGIN) / (y1 - y0));
    const ox = (CANVAS - scale * (x1 - x0)) / 2, oy = (CANVAS - scale * (y1 - y0)) / 2;
    return {
      scale: scale, x0: x0, y0: y0, ox: ox, oy: oy,
      px: (x) => ox + (x - x0) * scale,
      py: (y) => CANVAS - oy - (y - y0) * scale,
    };
  }

  // ---------------------------------------------------------------- one panel

  function element(tag, attrs, text) {
    const e = document.createElement(tag);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  }

  // n small bars over an axis of their indices (every fifth when many)
  function bars(n, cls) {
    const box = element("div", { class: "bars " + (cls || "") });
    const axis = element("div", { class: "axis " + (cls || "") });
    const items = [];
    const every = n > 16 ? 5 : 1;
    const width = cls === "ir" ? IR_BAR : n <= 16 ? 16 : n <= 32 ? 8 : 4;
    for (let k = 0; k < n; ++k) {
      const b = element("span");
      b.style.width = `${width}px`;
      box.appendChild(b);
      items.push(b);
      const tick = element("span", {}, k % every === 0 ? String(k) : "");
      tick.style.width = `${width}px`;
      axis.appendChild(tick);
    }
    return { box: box, axis: axis, items: items };
  }

  // a row of the step panel holding n small bars over their indices, and a line under them (the readings' values,
  // or the chosen action's)
  function barRow(table, label, field, n, cls) {
    const cell = infoRow(table, label, field);
    const b = bars(n, cls);
    b.value = element("div", { class: cls === "ir" ? "axis ir" : "value" });
    cell.append(b.box, b.axis, b.value);
    return b;
  }

  function infoRow(table, label, field) {
    const tr = element("tr");
    tr.appendChild(element("td", {}, label));
    const td = element("td", { "data-field": field });
    tr.appendChild(td);
    table.appendChild(tr);
    return td;
  }

  function buildPanel(p, index) {
    const sec = element("section", { class: "panel", "data-panel": String(index) });
    const h = element("h2", {}, p.label + " ");
    const run = p.run === null ? "" : ` · run ${p.run}`;
    h.appendChild(element("small", {}, `${p.arena.name}${run} · epoch ${p.epoch}`));
    sec.appendChild(h);
    const canvas = element("canvas", { width: String(CANVAS), height: String(CANVAS) });
    const dpr = window.devicePixelRatio || 1;
    canvas.width = Math.round(CANVAS * dpr);
    canvas.height = Math.round(CANVAS * dpr);
    canvas.style.width = canvas.style.height = `${CANVAS}px`;
    sec.appendChild(canvas);
    const table = element("table");
    const cells = {
      step: infoRow(table, "step", "step"),
      pose: infoRow(table, "pose", "pose"),
      counts: infoRow(table, "so far", "counts"),
      wheels: infoRow(table, "wheels", "wheels"),
    };
    const ir = barRow(table, "IR readings", "ir", robot.ir_mounts.length, "ir");
    let q = null, stay = null;
    if (p.learns) {
      cells.state = infoRow(table, "state i", "state");
      cells.mode = infoRow(table, "mode", "mode");
      cells.action = infoRow(table, "action j", "action");
      cells.score = infoRow(table, "score", "score");
      q = barRow(table, "Q(i, ·)", "q", p.n_a);
      stay = barRow(table, "Pr(stay | i, ·)", "stay", p.n_a);
    }
    sec.appendChild(table);
    sec.appendChild(element("p", { class: "check" },
      `epoch ${p.epoch} (world seed ${p.seed}): p1 ${p.p1}, p2 ${p.p2}, collisions ${p.collisions}; ${p.checked}`));
    const ctx = canvas.getContext("2d");
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    return {
      data: p, section: sec, canvas: canvas, ctx: ctx, view: makeView(p.arena.bounds), cells: cells, irBars: ir,
      irValues: ir.value, qBars: q, stayBars: stay, qValue: q && q.value, stayValue: stay && stay.value, drawn: null,
      visitImage: null, a: null,
    };
  }

  // the visits of the earlier epochs as an image of the coverage grid: white to dark green, log scale
  function visitImage(panel) {
    const n = panel.data.arena.grid, v = panel.a.visits.v;
    let most = 0;
    for (let i = 0; i < v.length; ++i) most = Math.max(most, v[i]);
    if (most === 0) return null;
    const img = document.createElement("canvas");
    img.width = n;
    img.height = n;
    const c = img.getContext("2d");
    const pixels = c.createImageData(n, n);
    for (let r = 0; r < n; ++r)
      for (let col = 0; col < n; ++col) {
        const count = v[r * n + col];
        // row 0 is the grid's lowest row (y = y0): the image's last
        const at = ((n - 1 - r) * n + col) * 4;
        if (count === 0) continue;
        const f = Math.log(1 + count) / Math.log(1 + most);
        pixels.data[at] = Math.round(222 - 180 * f);
        pixels.data[at + 1] = Math.round(240 - 110 * f);
        pixels.data[at + 2] = Math.round(222 - 160 * f);
        pixels.data[at + 3] = 255;
      }
    c.putImageData(pixels, 0, 0);
    return img;
  }

  // lines every 0.1 m (every metre on a large arena), darker at whole metres, labelled along two sides
  function drawGrid(ctx, view, bounds) {
    const [x0, y0, x1, y1] = bounds;
    const span = Math.max(x1 - x0, y1 - y0);
    const minor = span <= 3 ? 0.1 : 1;
    const every = span <= 1.2 ? 0.1 : span <= 3 ? 0.5 : 1;
    const on = (v, step) => Math.abs(v / step - Math.round(v / step)) < 1e-6;
    ctx.font = "10px system-ui, sans-serif";
    ctx.fillStyle = "#777";
    ctx.lineWidth = 1;
    // one axis's lines from lo to hi m: line(v) gives a line's ends, label(v) where its label goes, in px
    const axis = (lo, hi, line, label, align) => {
      ctx.textAlign = align;
      for (let k = Math.ceil(lo / minor - 1e-9); k * minor <= hi + 1e-9; ++k) {
        const v = k * minor;
        const [a, b, c, d] = line(v);
        ctx.strokeStyle = on(v, 1) ? "#a8a8a8" : "#e6e6e6";
        ctx.beginPath();
        ctx.moveTo(a, b);
        ctx.lineTo(c, d);
        ctx.stroke();
        if (on(v, every)) ctx.fillText(v.toFixed(every < 1 ? 1 : 0), ...label(v));
      }
    };
    axis(x0, x1, (x) => [view.px(x), view.py(y0), view.px(x), view.py(y1)], (x) => [view.px(x), view.py(y0) + 14],
      "center");
    axis(y0, y1, (y) => [view.px(x0), view.py(y), view.px(x1), view.py(y)], (y) => [view.px(x0) - 5, view.py(y) + 3],
      "right");
    ctx.textAlign = "left";
    ctx.fillText("m", view.px(x1) + 12, view.py(y0) + 14);
  }

  // a reading's strength in [0, 1]: 0 at the value beyond the IR range, 1 at the sensor's maximum
  function strength(reading) {
    return Math.max(0, Math.min(1, (reading - robot.ir_far) / (robot.ir_max - robot.ir_far)));
  }

  function draw(panel, t) {
    const p = panel.data, a = panel.a, ctx = panel.ctx, view = panel.view;
    const T = data.steps;
    ctx.fillStyle = "#ffffff";
    ctx.fillRect(0, 0, CANVAS, CANVAS);
    const [x0, y0] = p.arena.bounds;
    if (state.showVisits && panel.visitImage) {
      const side = p.arena.square * view.scale;
      ctx.imageSmoothingEnabled = false;
      ctx.drawImage(panel.visitImage, view.px(x0), view.py(y0) - side, side, side);
    }
    drawGrid(ctx, view, p.arena.bounds);
    // the trail: the centre's path from the start to this frame
    ctx.strokeStyle = "rgba(31, 119, 180, 0.85)";
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.moveTo(view.px(a.x.v[0]), view.py(a.y.v[0]));
    for (let k = 1; k <= t; ++k) ctx.lineTo(view.px(a.x.v[k]), view.py(a.y.v[k]));
    ctx.stroke();
    // the walls
    ctx.strokeStyle = "#222222";
    ctx.lineWidth = 3;
    ctx.lineCap = "round";
    ctx.beginPath();
    for (const [wx1, wy1, wx2, wy2] of p.arena.walls) {
      ctx.moveTo(view.px(wx1), view.py(wy1));
      ctx.lineTo(view.px(wx2), view.py(wy2));
    }
    ctx.stroke();
    ctx.lineCap = "butt";
    const x = a.x.v[t], y = a.y.v[t], th = a.theta.v[t];
    const c = Math.cos(th), s = Math.sin(th);
    // the rays of the readings taken here (the last frame, the epoch's end, has none)
    if (t < T) {
      const ir = row(a.ir, t), ray = row(a.ray, t);
      robot.ir_mounts.forEach(([mx, my, deg], k) => {
        const sx = x + c * mx - s * my, sy = y + s * mx + c * my;
        const ang = th + deg * Math.PI / 180;
        const len = Math.min(ray[k], robot.ir_range);
        const ex = sx + Math.cos(ang) * len, ey = sy + Math.sin(ang) * len;
        const f = strength(ir[k]);
        ctx.strokeStyle = `rgb(${Math.round(190 + 24 * f)}, ${Math.round(190 - 151 * f)}, ${Math.round(190 - 150 * f)})`;
        ctx.lineWidth = 1 + 4 * f;
        ctx.beginPath();
        ctx.moveTo(view.px(sx), view.py(sy));
        ctx.lineTo(view.px(ex), view.py(ey));
        ctx.stroke();
        if (ray[k] < robot.ir_range) {
          ctx.fillStyle = ctx.strokeStyle;
          ctx.beginPath();
          ctx.arc(view.px(ex), view.py(ey), 2 + 2 * f, 0, 2 * Math.PI);
          ctx.fill();
        }
      });
    }
    // the robot: its disk and its heading
    const cx = view.px(x), cy = view.py(y), radius = robot.radius * view.scale;
    ctx.fillStyle = "#f28e2b";
    ctx.strokeStyle = "#7a3d00";
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.arc(cx, cy, radius, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    ctx.strokeStyle = "#222222";
    ctx.lineWidth = 2.5;
    ctx.beginPath();
    ctx.moveTo(cx, cy);
    ctx.lineTo(cx + c * radius, cy - s * radius);
    ctx.stroke();
    panel.drawn = { x: cx, y: cy, theta: th, radius: radius };
  }

  function setBars(b, values, most, chosen) {
    b.items.forEach((item, k) => {
      const f = most > 0 ? Math.max(0, Math.min(1, values[k] / most)) : 0;
      item.style.height = `${Math.max(1, Math.round(34 * f))}px`;
      item.title = values[k].toFixed(3);
      item.className = k === chosen ? "chosen" : "";
    });
  }

  function fill(panel, t) {
    const p = panel.data, a = panel.a, cells = panel.cells, T = data.steps;
    const end = t === T;
    cells.step.textContent = end ? `${T} (the epoch's end)` : `${t}`;
    const deg = a.theta.v[t] * 180 / Math.PI;
    cells.pose.textContent = `x ${a.x.v[t].toFixed(3)} m, y ${a.y.v[t].toFixed(3)} m, heading ${deg.toFixed(1)}°`;
    const counts = row(a.counts, t);
    cells.counts.textContent = `p1 ${counts[0]}, p2 ${counts[1]}, collisions ${counts[2]}`;
    if (end) {
      cells.wheels.textContent = "—";
      setBars(panel.irBars, new Float64Array(robot.ir_mounts.length), 1, -1);
      panel.irValues.textContent = "";
      for (const k of ["state", "mode", "action", "score"]) if (cells[k]) cells[k].textContent = "—";
      if (p.learns) {
        setBars(panel.qBars, new Float64Array(p.n_a), 1, -1);
        setBars(panel.stayBars, new Float64Array(p.n_a), 1, -1);
        panel.qValue.textContent = "";
        panel.stayValue.textContent = "";
      }
      return;
    }
    const w = row(a.wheels, t);
    cells.wheels.textContent = `left ${Math.round(w[0])}, right ${Math.round(w[1])} steps/s`;
    const ir = row(a.ir, t);
    setBars(panel.irBars, Array.from(ir, (v) => v - robot.ir_far), robot.ir_max - robot.ir_far, -1);
    panel.irValues.replaceChildren(...Array.from(ir, (v) => {
      const e = element("span", {}, String(Math.round(v)));
      e.style.width = `${IR_BAR}px`;
      return e;
    }));
    if (!p.learns) return;
    const [mode, i, j] = row(a.decision, t);
    cells.state.textContent = String(i);
    cells.mode.replaceChildren(element("span", { class: `mode mode-${robot.modes[mode]}` }, robot.modes[mode]));
    cells.action.textContent = String(j);
    cells.score.textContent = robot.modes[mode] === "curious" ? a.score.v[t].toFixed(3) : "— (not curious)";
    const q = row(a.q, t), stay = row(a.stay, t);
    setBars(panel.qBars, q, p.q_max, j);
    setBars(panel.stayBars, stay, 1, j);
    panel.qValue.textContent = `Q(${i}, ${j}) = ${q[j].toFixed(3)} nats of at most ${p.q_max.toFixed(2)}`;
    panel.stayValue.textContent = `Pr(stay | ${i}, ${j}) = ${stay[j].toFixed(3)}`;
  }

  // ---------------------------------------------------------------- playing

  const ui = {
    play: document.getElementById("play"), back: document.getElementById("back"), fwd: document.getElementById("fwd"),
    speed: document.getElementById("speed"), scrub: document.getElementById("scrub"),
    label: document.getElementById("step-label"), visits: document.getElementById("visits"),
    status: document.getElementById("status"),
  };

  function setFrame(t) {
    if (!state.ready) return;
    state.frame = Math.max(0, Math.min(state.frames - 1, t));
    for (const panel of state.panels) {
      draw(panel, state.frame);
      fill(panel, state.frame);
    }
    ui.scrub.value = String(state.frame);
    ui.label.textContent = state.frame === data.steps ? `end (${data.steps} steps)` : `step ${state.frame} of ${data.steps}`;
  }
  state.setFrame = setFrame;

  let last = null, owed = 0;
  function tick(now) {
    if (!state.playing) return;
    if (last !== null) {
      owed += (now - last) / 1000 * state.speed / robot.dt;
      const n = Math.floor(owed);
      if (n > 0) {
        owed -= n;
        setFrame(state.frame + n);
        if (state.frame === state.frames - 1) pause();
      }
    }
    last = now;
    if (state.playing) requestAnimationFrame(tick);
  }

  function play() {
    if (state.frame === state.frames - 1) setFrame(0);
    state.playing = true;
    last = null;
    owed = 0;
    ui.play.innerHTML = "&#10074;&#10074; pause";
    requestAnimationFrame(tick);
  }

  function pause() {
    state.playing = false;
    ui.play.innerHTML = "&#9654; play";
  }

  function step(by) {
    pause();
    setFrame(state.frame + by);
  }
  state.play = play;
  state.pause = pause;

  ui.play.addEventListener("click", () => { (state.playing ? pause : play)(); ui.play.blur(); });
  ui.back.addEventListener("click", () => { step(-1); ui.back.blur(); });
  ui.fwd.addEventListener("click", () => { step(1); ui.fwd.blur(); });
  ui.speed.addEventListener("change", () => { state.speed = Number(ui.speed.value); });
  ui.scrub.addEventListener("input", () => { pause(); setFrame(Number(ui.scrub.value)); });
  ui.visits.addEventListener("change", () => { state.showVisits = ui.visits.checked; setFrame(state.frame); });
  document.addEventListener("keydown", (e) => {
    if (e.altKey || e.ctrlKey || e.metaKey) return;
    if (e.key === " ") (state.playing ? pause : play)();
    else if (e.key === "ArrowRight") step(1);
    else if (e.key === "ArrowLeft") step(-1);
    else return;
    e.preventDefault();
  });

  // ---------------------------------------------------------------- start

  async function start() {
    if (data.format !== "evite-replay-1") throw new Error(`unknown page format ${data.format}`);
    if (typeof DecompressionStream === "undefined")
      throw new Error("this browser has no DecompressionStream: open the page in a browser of 2023 or later");
    document.getElementById("note").textContent = data.note;
    const main = document.getElementById("panels");
    for (const [index, p] of data.panels.entries()) {
      const panel = buildPanel(p, index);
      panel.a = {};
      for (const name in p.arrays) panel.a[name] = await decode(p.arrays[name]);
      panel.visitImage = visitImage(panel);
      main.appendChild(panel.section);
      state.panels.push(panel);
    }
    ui.scrub.max = String(data.steps);
    state.speed = Number(ui.speed.value);
    state.ready = true;
    ui.status.textContent = "";
    setFrame(0);
  }

  start().catch((e) => {
    state.error = String(e);
    ui.status.textContent = `The page cannot play: ${e.message || e}`;
    ui.status.className = "error";
  });
})();
