"use strict";
// The reach plan viewer. Draws the world as reach-render's frames do (draw.rs: the same
// layout, colours and order), the robot at any time of its trajectory, and the timeline of
// boom lengths and tensions (timeline.rs) with a cursor. Data: the JSON block above.
(function () {
  const D = JSON.parse(document.getElementById("reach-data").textContent);
  const C = D.colours;
  const S = D.samples;
  const N = S.t.length;
  const steps = D.steps;
  const nSteps = steps.length;
  const LIFTED = D.lifted / 1000;
  const PHASES = ["release", "retract", "swivel", "extend", "grasp", "translate"];
  const PARTS = ["foot1", "foot2", "foot3", "foot4", "body"];
  const FONT = '"DejaVu Sans", "Liberation Sans", Arial, sans-serif';
  const PX_PER_PT = 100 / 72;
  const TITLE_EM = 12 * PX_PER_PT, TICK_EM = 10 * PX_PER_PT, LABEL_EM = 16 * PX_PER_PT;
  const TICK_LEN = 3.5 * PX_PER_PT, TICK_PAD = 3.5 * PX_PER_PT, TITLE_PAD = 6 * PX_PER_PT;

  // Configurations: 10 integers (feet 1..4, body; x, y each); configs[k] after step k.
  const configs = [D.start.slice()];
  for (const s of steps) {
    const c = configs[configs.length - 1].slice();
    c[2 * s[0]] = s[1];
    c[2 * s[0] + 1] = s[2];
    configs.push(c);
  }
  const endMs = (k) => steps[k][3] + steps[k][4];
  const totalMs = D.totalMs;

  // ---- time ----
  // Steps finished at time t (ms): those that end at or before t.
  function finished(t) {
    let lo = 0, hi = nSteps;
    while (lo < hi) {
      const m = (lo + hi) >> 1;
      if (endMs(m) <= t) lo = m + 1; else hi = m;
    }
    return lo;
  }
  // First sample index with time >= t (the end of the step that ends at t).
  function firstAt(t) {
    let lo = 0, hi = N;
    while (lo < hi) {
      const m = (lo + hi) >> 1;
      if (S.t[m] < t) lo = m + 1; else hi = m;
    }
    return Math.min(lo, N - 1);
  }
  // Last sample index with time <= t (0 when none).
  function sampleAt(t) {
    let lo = 0, hi = N;
    while (lo < hi) {
      const m = (lo + hi) >> 1;
      if (S.t[m] <= t) lo = m + 1; else hi = m;
    }
    return Math.max(0, lo - 1);
  }
  function wrap(a) {
    while (a > Math.PI) a -= 2 * Math.PI;
    while (a <= -Math.PI) a += 2 * Math.PI;
    return a;
  }
  // The sample columns at time t, linearly interpolated (angles the short way round).
  function interp(t) {
    const j = sampleAt(t), k = Math.min(j + 1, N - 1);
    const span = S.t[k] - S.t[j];
    const w = span > 0 ? Math.min(1, Math.max(0, (t - S.t[j]) / span)) : 0;
    const lerp = (a, b) => a + (b - a) * w;
    const out = { body: [lerp(S.body[2 * j], S.body[2 * k]) / 1000, lerp(S.body[2 * j + 1], S.body[2 * k + 1]) / 1000],
      len: [], ang: [], ten: [], j: w < 0.5 ? j : k };
    for (let b = 0; b < 4; b++) {
      out.len.push(lerp(S.len[4 * j + b], S.len[4 * k + b]) / 1000);
      const a0 = S.ang[4 * j + b] / 1000, a1 = S.ang[4 * k + b] / 1000;
      out.ang.push(a0 + wrap(a1 - a0) * w);
      out.ten.push(lerp(S.ten[4 * j + b], S.ten[4 * k + b]) / 1000);
    }
    return out;
  }

  // ---- poses ----
  const centre = (c, i) => [c[2 * i] + 0.5, c[2 * i + 1] + 0.5];
  function poseOf(c) {
    return { body: [c[8], c[9]], feet: [0, 1, 2, 3].map((i) => ({ tip: centre(c, i), side: 1, lifted: false })) };
  }
  // The robot at time t: at rest in a configuration between actions; during an action
  // the body and the moving boom follow the samples, as pose.rs does from the trajectory.
  function poseAt(t) {
    const done = finished(t);
    if (done >= nSteps || t <= steps[done][3]) return { pose: poseOf(configs[done]), done, action: -1 };
    const s = steps[done], from = configs[done], to = configs[done + 1];
    const q = interp(t);
    const pose = poseOf(from);
    pose.body = q.body;
    const i = s[0];
    let phase = 5;
    if (i < 4) {
      let progress = 1;
      phase = 0;
      for (const p of s[5]) {
        if (t >= p[1]) {
          phase = p[0];
          progress = p[2] > 0 ? Math.min(1, (t - p[1]) / p[2]) : 1;
        }
      }
      const [ox, oy] = D.corners[i];
      const sh = [pose.body[0] + ox, pose.body[1] + oy];
      let tip = [sh[0] + q.len[i] * Math.cos(q.ang[i]), sh[1] + q.len[i] * Math.sin(q.ang[i])];
      let side = LIFTED;
      if (phase === 0) { tip = centre(from, i); side = 1 + (LIFTED - 1) * progress; }
      if (phase === 4) { tip = centre(to, i); side = LIFTED + (1 - LIFTED) * progress; }
      pose.feet[i] = { tip, side, lifted: true };
    }
    return { pose, done, action: done, phase, q };
  }

  // ---- the world, as draw.rs draws it ----
  const [FW, FH] = D.fig, [WW, WH] = D.world;
  const vp = (function () {
    const bx0 = 0.125 * FW, bx1 = 0.9 * FW, by0 = 0.12 * FH, by1 = 0.89 * FH;
    const scale = Math.min((bx1 - bx0) / WW, (by1 - by0) / WH);
    return { scale, left: (bx0 + bx1) / 2 - scale * WW / 2, top: (by0 + by1) / 2 - scale * WH / 2 };
  })();
  const px = (x, y) => [vp.left + x * vp.scale, vp.top + (D.yDown ? y : WH - y) * vp.scale];
  const pix = (x, y) => px(x, y).map(Math.round);

  function setup(canvas, w, h) {
    const r = window.devicePixelRatio || 1;
    canvas.width = Math.round(w * r);
    canvas.height = Math.round(h * r);
    canvas.style.width = w + "px";
    canvas.style.height = h + "px";
    const g = canvas.getContext("2d");
    g.setTransform(r, 0, 0, r, 0, 0);
    return g;
  }
  const world = document.getElementById("world");
  const g = setup(world, FW, FH);

  function rect(x0, y0, x1, y1, colour) {
    const a = px(x0, y0), b = px(x1, y1);
    g.fillStyle = colour;
    g.fillRect(Math.min(a[0], b[0]), Math.min(a[1], b[1]), Math.abs(b[0] - a[0]), Math.abs(b[1] - a[1]));
  }
  function line(pts, colour, width) {
    g.strokeStyle = colour;
    g.lineWidth = width;
    g.lineJoin = "round";
    g.lineCap = "butt";
    g.beginPath();
    pts.forEach((p, k) => {
      const [x, y] = px(p[0], p[1]);
      // Odd widths on pixel centres, so a 1 px line is one pixel wide.
      const o = width % 2 ? 0.5 : 0;
      if (k) g.lineTo(Math.round(x) + o, Math.round(y) + o); else g.moveTo(Math.round(x) + o, Math.round(y) + o);
    });
    g.stroke();
  }
  function dot(p, r, colour) {
    const [x, y] = px(p[0], p[1]);
    g.fillStyle = colour;
    g.beginPath();
    g.arc(x, y, r, 0, 2 * Math.PI);
    g.fill();
  }
  const legWidth = Math.max(1, Math.round(vp.scale / 15));
  const swivelR = Math.max(2, Math.round(vp.scale * 0.135));
  function robot(p, feet, body, ink) {
    const foot = (f, colour) => {
      const h = f.side / 2;
      rect(f.tip[0] - h, f.tip[1] - h, f.tip[0] + h, f.tip[1] + h, colour);
    };
    p.feet.forEach((f, i) => { if (!f.lifted) foot(f, feet[i]); });
    rect(p.body[0], p.body[1], p.body[0] + 1, p.body[1] + 1, body);
    p.feet.forEach((f, i) => {
      const [ox, oy] = D.corners[i];
      const sh = [p.body[0] + ox, p.body[1] + oy];
      line([sh, f.tip], ink, legWidth);
      if (D.swivels) { dot(sh, swivelR, ink); dot(f.tip, swivelR, ink); }
    });
    p.feet.forEach((f, i) => {
      if (!f.lifted) return;
      foot(f, feet[i]);
      const h = f.side / 2, [x, y] = f.tip;
      line([[x - h, y - h], [x + h, y - h], [x + h, y + h], [x - h, y + h], [x - h, y - h]], ink, 1);
    });
  }
  function text(s, em, x, y, align, italic) {
    g.fillStyle = C.ink;
    g.font = (italic ? "italic " : "") + em.toFixed(2) + "px " + FONT;
    g.textAlign = align;
    g.textBaseline = "alphabetic";
    g.fillText(s, x, y);
    return g.measureText(s).width;
  }
  function drawWorld(p, ghostsFrom) {
    g.fillStyle = C.paper;
    g.fillRect(0, 0, FW, FH);
    for (const r of D.obstacles) rect(r[0], r[1], r[2], r[3], C.obstacle);
    if (D.anchors) {
      const r = Math.max(2, Math.round(vp.scale * 0.12));
      for (const a of D.anchors) dot([a[0] + 0.5, a[1] + 0.5], r, C.anchor);
    }
    for (let k = ghostsFrom; k < D.subgoals.length; k++) {
      robot(poseOf(D.subgoals[k]), [C.ghost, C.ghost, C.ghost, C.ghost], C.ghost, C.ghostLeg);
    }
    for (let x = 0; x < WW; x += D.tick) line([[x, 0], [x, WH]], C.grid, 1);
    for (let y = 0; y < WH; y += D.tick) line([[0, y], [WW, y]], C.grid, 1);
    robot(p, C.feet, C.body, C.ink);
    if (D.showPath) {
      if (D.path.length > 1) line(D.path, C.path, 2);
      for (const [c, label] of [[D.start, "init"], [D.goal, "goal"]]) {
        dot([c[8], c[9]], 4, C.path);
        const [x, y] = pix(c[8], c[9]);
        const w = text("x", LABEL_EM, x + 2, y - 1, "left", true);
        text(label, LABEL_EM * 0.7, x + 2 + w, y + Math.round(LABEL_EM * 0.1), "left", true);
      }
    }
    // Axes: the frame, ticks, tick labels and title.
    const a = pix(0, 0), b = pix(WW, WH);
    const x0 = Math.min(a[0], b[0]), x1 = Math.max(a[0], b[0]), y0 = Math.min(a[1], b[1]), y1 = Math.max(a[1], b[1]);
    g.strokeStyle = C.ink;
    g.lineWidth = 1;
    g.strokeRect(x0 + 0.5, y0 + 0.5, x1 - x0, y1 - y0);
    const len = Math.round(TICK_LEN), pad = Math.round(TICK_LEN + TICK_PAD), cap = Math.round(0.73 * TICK_EM);
    g.beginPath();
    for (let x = 0; x < WW; x += D.tick) {
      const [tx] = pix(x, 0);
      g.moveTo(tx + 0.5, y1); g.lineTo(tx + 0.5, y1 + len);
    }
    for (let y = 0; y < WH; y += D.tick) {
      const [, ty] = pix(0, y);
      g.moveTo(x0 - len, ty + 0.5); g.lineTo(x0, ty + 0.5);
    }
    g.stroke();
    for (let x = 0; x < WW; x += D.tick) text(String(x), TICK_EM, pix(x, 0)[0], y1 + pad + cap, "center");
    for (let y = 0; y < WH; y += D.tick) text(String(y), TICK_EM, x0 - pad, pix(0, y)[1] + Math.round(cap / 2), "right");
    text(D.title, TITLE_EM, (x0 + x1) / 2, y0 - Math.round(TITLE_PAD), "center");
  }

  // ---- the timeline, as timeline.rs plots it ----
  const hasHold = Array.isArray(S.hold);
  const TW = Math.max(FW + 16 + 360, 900);
  const TL = 78, TR = 20, PANEL = 120, GAP = 14, TOP = 30, AXIS = 40;
  const panels = [
    { name: "boom length (cells)", col: S.len, unit: 1, max: 0 },
    { name: "tension (N)", col: S.ten, unit: 0.5, max: 0, gaps: true },
  ];
  if (hasHold) panels.push({ name: "hold probability", col: null, unit: 1, max: 1, fixed: true });
  for (const p of panels) {
    if (p.fixed) continue;
    let m = p === panels[0] ? D.limits[0] / 1000 : D.limits[2] / 1000;
    for (let k = 0; k < p.col.length; k++) m = Math.max(m, p.col[k] / 1000);
    p.max = Math.max(1, Math.ceil((m * 1.08) / p.unit)) * p.unit;
  }
  panels.forEach((p, k) => { p.y0 = TOP + k * (PANEL + GAP); p.y1 = p.y0 + PANEL; });
  const TH = TOP + panels.length * (PANEL + GAP) - GAP + AXIS;
  const timeline = document.getElementById("timeline");
  const tg = setup(timeline, TW, TH);
  const tx = (t) => TL + (t / Math.max(totalMs, 1)) * (TW - TL - TR);
  const ty = (p, v) => p.y1 - (v / p.max) * (p.y1 - p.y0);
  const cache = document.createElement("canvas");
  const cg = setup(cache, TW, TH);
  function niceStep(range, n) {
    if (!(range > 0)) return 1;
    const raw = range / n, mag = Math.pow(10, Math.floor(Math.log10(raw)));
    for (const f of [1, 2, 5, 10]) if (f * mag >= raw) return f * mag;
    return 10 * mag;
  }
  function drawTimelineOnce() {
    const h = cg;
    h.fillStyle = "#fff";
    h.fillRect(0, 0, TW, TH);
    h.font = "12px " + FONT;
    h.fillStyle = C.ink;
    h.textBaseline = "middle";
    // Legend.
    let lx = TL;
    const key = (draw, label) => {
      draw(lx, 12);
      h.fillStyle = C.ink;
      h.textAlign = "left";
      h.fillText(label, lx + 24, 12);
      lx += 30 + h.measureText(label).width + 14;
    };
    C.booms.forEach((c, i) => key((x, y) => { h.strokeStyle = c; h.lineWidth = 3; h.beginPath(); h.moveTo(x, y); h.lineTo(x + 20, y); h.stroke(); }, "boom " + (i + 1)));
    key((x, y) => { h.fillStyle = C.spans[0]; h.fillRect(x, y - 6, 20, 12); }, "foot move (its tint)");
    key((x, y) => { h.fillStyle = C.bodySpan; h.fillRect(x, y - 6, 20, 12); }, "body move");
    key((x, y) => { h.fillStyle = C.violation; h.fillRect(x, y - 6, 20, 12); }, "breaks the model");
    const bad = new Set(D.violations.map((v) => v[0]));
    for (const p of panels) {
      for (let k = 0; k < nSteps; k++) {
        const s = steps[k];
        h.fillStyle = s[0] < 4 ? C.spans[s[0]] : C.bodySpan;
        h.fillRect(tx(s[3]), p.y0, tx(endMs(k)) - tx(s[3]), PANEL);
        if (k) { h.fillStyle = "#fff"; h.fillRect(Math.round(tx(s[3])), p.y0, 1, PANEL); }
      }
      // Y ticks and grid.
      h.textAlign = "right";
      const st = niceStep(p.max, 4);
      for (let v = 0; v <= p.max + 1e-9; v += st) {
        const y = Math.round(ty(p, v)) + 0.5;
        h.strokeStyle = "rgba(160,160,160,0.6)";
        h.lineWidth = 1;
        h.beginPath(); h.moveTo(TL, y); h.lineTo(TW - TR, y); h.stroke();
        h.fillStyle = C.ink;
        h.fillText(String(+v.toFixed(2)), TL - 6, y);
      }
      h.save();
      h.translate(14, (p.y0 + p.y1) / 2);
      h.rotate(-Math.PI / 2);
      h.textAlign = "center";
      h.fillText(p.name, 0, 0);
      h.restore();
      h.strokeStyle = C.ink;
      h.strokeRect(TL + 0.5, p.y0 + 0.5, TW - TL - TR, PANEL);
      if (p.gaps) {
        for (let k = 0; k < nSteps; k++) {
          if (!bad.has(k + 1)) continue;
          h.fillStyle = C.violation;
          h.fillRect(tx(steps[k][3]), p.y0, Math.max(2, tx(endMs(k)) - tx(steps[k][3])), 5);
        }
      }
      // Curves: one line per boom; tensions break where no tensions hold the body.
      const series = p.col ? [0, 1, 2, 3] : [0];
      series.forEach((b) => {
        h.strokeStyle = p.col ? C.booms[b] : C.ink;
        h.lineWidth = 1.5;
        h.beginPath();
        let pen = false;
        for (let j = 0; j < N; j++) {
          const held = (S.flags[j] & 16) !== 0;
          if (p.gaps && !held) { pen = false; continue; }
          const v = p.col ? p.col[4 * j + b] / 1000 : S.hold[j] / 10000;
          const x = tx(S.t[j]), y = ty(p, v);
          if (pen) h.lineTo(x, y); else h.moveTo(x, y);
          pen = true;
        }
        h.stroke();
      });
    }
    // Violations: a red tick at each instant, on every panel.
    h.fillStyle = C.violation;
    for (const v of D.violations) {
      const x = Math.round(tx(v[1]));
      for (const p of panels) h.fillRect(x, p.y1 - 6, 1, 6);
    }
    // Time axis.
    const last = panels[panels.length - 1];
    const st = niceStep(totalMs / 1000, 10);
    h.textAlign = "center";
    h.textBaseline = "top";
    h.fillStyle = C.ink;
    for (let v = 0; v <= totalMs / 1000 + 1e-9; v += st) {
      const x = Math.round(tx(v * 1000)) + 0.5;
      h.beginPath(); h.moveTo(x, last.y1); h.lineTo(x, last.y1 + 4); h.stroke();
      h.fillText(String(+v.toFixed(2)), x, last.y1 + 6);
    }
    h.fillText("time (s)", (TL + TW - TR) / 2, last.y1 + 22);
  }

  // ---- state, controls and readout ----
  const scrub = document.getElementById("scrub");
  const playBtn = document.getElementById("play");
  const speedSel = document.getElementById("speed");
  const readout = document.getElementById("readout");
  const list = document.getElementById("violations");
  scrub.max = String(totalMs);
  scrub.style.width = "100%";
  for (const v of [10, 25, 50, 100, 250]) {
    const o = document.createElement("option");
    o.value = String(v);
    o.textContent = v + "x";
    if (v === 50) o.selected = true;
    speedSel.appendChild(o);
  }
  document.getElementById("page").style.width = TW + "px";
  let t = 0, playing = false, lastFrame = 0, current = null;

  const fmt = (ms) => (ms / 1000).toFixed(1);
  const pct = (p) => (p / 100).toFixed(2) + " %";
  const head = document.getElementById("head");
  const broken = D.violations.length;
  head.innerHTML = "";
  const part = (html) => { const s = document.createElement("span"); s.innerHTML = html; head.appendChild(s); head.appendChild(document.createTextNode(" \u00b7 ")); return s; };
  part("<b></b>").firstChild.textContent = D.scenario;
  part("").textContent = D.planner + ", " + D.status + ", " + D.constraints;
  part("").textContent = nSteps + " actions, " + fmt(totalMs) + " s of motion";
  if (D.success !== null) part("").textContent = "success probability " + pct(D.success);
  const vs = part("");
  vs.textContent = broken === 0 ? "within every limit of the physical model" : broken + (broken === 1 ? " violation" : " violations") + " of the physical model";
  if (broken) vs.className = "bad";
  head.removeChild(head.lastChild);

  if (!broken) {
    const li = document.createElement("li");
    li.textContent = "none";
    li.style.color = "inherit";
    li.style.cursor = "default";
    list.appendChild(li);
  }
  const items = D.violations.map((v) => {
    const li = document.createElement("li");
    li.textContent = v[4];
    li.addEventListener("click", () => { pause(); seek(v[1]); });
    list.appendChild(li);
    return li;
  });

  function update() {
    const st = poseAt(t);
    current = st;
    drawWorld(st.pose, D.next[st.done]);
    const inAction = st.action >= 0;
    const stepNo = inAction ? st.action + 1 : st.done;
    const here = D.violations.map((v, k) => [v, k]).filter(([v]) => inAction && v[0] === stepNo);
    world.classList.toggle("broken", here.length > 0);
    items.forEach((li, k) => li.classList.toggle("here", here.some(([, j]) => j === k)));
    // Readout: during an action the samples at t; at rest the sample that ends the step,
    // every foot gripping.
    const j = inAction ? sampleAt(t) : firstAt(t);
    const q = st.q || interp(t);
    let html = "<div><b>" + (inAction ? "step " + stepNo + " of " + nSteps + " in progress" : "after step " + st.done + " of " + nSteps) + "</b></div>";
    if (inAction) {
      const s = steps[st.action];
      html += "<div>" + PARTS[s[0]] + " to (" + s[1] + ", " + s[2] + "), " + PHASES[st.phase] + "</div>";
    } else if (st.done > 0) {
      const s = steps[st.done - 1];
      html += "<div>" + PARTS[s[0]] + " moved to (" + s[1] + ", " + s[2] + ")</div>";
    } else {
      html += "<div>the start</div>";
    }
    html += "<div>t = " + (t / 1000).toFixed(2) + " s of " + fmt(totalMs) + " s</div>";
    const held = N > 0 && (S.flags[j] & 16) !== 0;
    if (N > 0) {
    html += "<table><tr><th></th><th>length</th><th>tension</th><th>grip</th></tr>";
    for (let b = 0; b < 4; b++) {
      const grip = !inAction || (S.flags[j] >> b) & 1;
      html += "<tr><td><span class=sw style=\"background:" + C.booms[b] + "\"></span>boom " + (b + 1) + "</td><td>" + q.len[b].toFixed(2) + "</td><td>" + (held ? q.ten[b].toFixed(2) + " N" : "&ndash;") + "</td><td>" + (grip ? "holds" : "free") + "</td></tr>";
    }
    html += "</table>";
    }
    if (N > 0 && !held) html += "<div class=bad>no tensions within the limits hold the body here</div>";
    if (hasHold && N > 0) html += "<div>hold probability here " + pct(S.hold[j]) + "</div>";
    for (const [v] of here) html += "<div class=bad>" + v[4].replace(/&/g, "&amp;").replace(/</g, "&lt;") + "</div>";
    readout.innerHTML = html;
    scrub.value = String(Math.round(t));
    // Timeline with its cursor.
    tg.clearRect(0, 0, TW, TH);
    tg.drawImage(cache, 0, 0, TW, TH);
    const x = Math.round(tx(t)) + 0.5;
    tg.strokeStyle = C.ink;
    tg.lineWidth = 1;
    tg.beginPath();
    tg.moveTo(x, panels[0].y0 - 4);
    tg.lineTo(x, panels[panels.length - 1].y1);
    tg.stroke();
    if (N > 0) panels.forEach((p) => {
      (p.col ? [0, 1, 2, 3] : [0]).forEach((b) => {
        if (p.gaps && !held) return;
        const v = p.col ? (p === panels[0] ? q.len[b] : q.ten[b]) : S.hold[j] / 10000;
        tg.fillStyle = p.col ? C.booms[b] : C.ink;
        tg.beginPath();
        tg.arc(x, ty(p, v), 3, 0, 2 * Math.PI);
        tg.fill();
      });
    });
  }

  function seek(ms) {
    t = Math.min(totalMs, Math.max(0, ms));
    update();
  }
  // The time of the configuration after step k (0: the start).
  const stepTime = (k) => (k <= 0 ? 0 : endMs(Math.min(k, nSteps) - 1));
  function goStep(k) {
    pause();
    seek(stepTime(Math.max(0, Math.min(nSteps, k))));
  }
  // Steps done, and whether t is exactly at rest after them.
  function where() {
    const done = finished(t);
    return { done, atRest: done >= nSteps || t <= steps[done][3] };
  }
  function stepBy(n) {
    const w = where();
    if (n > 0) goStep(w.done + n);
    else goStep(w.atRest ? w.done + n : w.done + n + 1);
  }
  function frame(now) {
    if (!playing) return;
    const dt = lastFrame ? now - lastFrame : 0;
    lastFrame = now;
    t = Math.min(totalMs, t + dt * Number(speedSel.value));
    update();
    if (t >= totalMs) { pause(); return; }
    requestAnimationFrame(frame);
  }
  function play() {
    if (playing) return;
    if (t >= totalMs) t = 0;
    playing = true;
    lastFrame = 0;
    playBtn.textContent = "Pause";
    requestAnimationFrame(frame);
  }
  function pause() {
    playing = false;
    playBtn.textContent = "Play";
  }
  playBtn.addEventListener("click", () => (playing ? pause() : play()));
  document.getElementById("prev").addEventListener("click", () => stepBy(-1));
  document.getElementById("next").addEventListener("click", () => stepBy(1));
  scrub.addEventListener("input", () => { pause(); seek(Number(scrub.value)); });
  function timelineSeek(e) {
    const r = timeline.getBoundingClientRect();
    const f = (e.clientX - r.left - TL) / (TW - TL - TR);
    pause();
    seek(f * totalMs);
  }
  let dragging = false;
  timeline.addEventListener("mousedown", (e) => { dragging = true; timelineSeek(e); });
  window.addEventListener("mousemove", (e) => { if (dragging) timelineSeek(e); });
  window.addEventListener("mouseup", () => { dragging = false; });
  window.addEventListener("keydown", (e) => {
    const big = e.shiftKey ? 10 : 1;
    switch (e.key) {
      case "ArrowRight": stepBy(big); break;
      case "ArrowLeft": stepBy(-big); break;
      case " ": playing ? pause() : play(); break;
      case "Home": goStep(0); break;
      case "End": goStep(nSteps); break;
      default: return;
    }
    e.preventDefault();
  }, true);

  document.getElementById("notes").textContent =
    "Keys: \u2190 \u2192 a step (Shift: 10), space play/pause, Home/End. Click the timeline to jump; click a violation to see it. " +
    N + " of the trajectory's " + D.samplesInFile + " samples are kept: " + D.sampling + ".";

  drawTimelineOnce();
  // Open at the step or time the address asks for (#step=24, #t=120.5), else the start.
  const m = /#(step|t)=([0-9.]+)/.exec(location.hash);
  if (m && m[1] === "step") goStep(Math.round(Number(m[2])));
  else seek(m ? Number(m[2]) * 1000 : 0);
  // For tests and scripts: the state, and the same moves as the controls.
  window.reachView = {
    state: () => ({ t, step: where().done, atRest: where().atRest, body: current.pose.body.slice(), feet: current.pose.feet.map((f) => f.tip.slice()) }),
    seek: (s) => { pause(); seek(s * 1000); },
    step: (k) => goStep(k),
    drawnMs: performance.now(),
  };
  document.documentElement.dataset.ready = "1";
})();
