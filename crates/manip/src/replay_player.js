// The replay player of the manip report (crates/manip/src/replay.rs): draws one frame of the
// replay in #replay-data into the top (x-y) and side (x-z) SVG views, with play/pause and a
// slider. Our own code; nothing is fetched. `#frame=N` in the URL selects frame N, and
// `#frame=N&play` starts playing from there.
(function () {
  "use strict";
  var NS = "http://www.w3.org/2000/svg";
  var PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"];
  var AXIS = ["#d62728", "#2ca02c", "#1f77b4"];
  var status = document.getElementById("replay-status");

  function fail(e) {
    status.setAttribute("data-replay-ok", "false");
    status.setAttribute("data-replay-error", String(e && e.message ? e.message : e));
    status.textContent = "replay failed: " + String(e && e.message ? e.message : e);
  }
  window.addEventListener("error", function (ev) { fail(ev.message); });

  function el(parent, name, attrs) {
    var e = document.createElementNS(NS, name);
    for (var k in attrs) { if (Object.prototype.hasOwnProperty.call(attrs, k)) { e.setAttribute(k, String(attrs[k])); } }
    parent.appendChild(e);
    return e;
  }

  // Object-to-world: world = centre + R * body.
  function toWorld(o, b) {
    var r = o.rotation, c = o.centre;
    return [
      c[0] + r[0][0] * b[0] + r[0][1] * b[1] + r[0][2] * b[2],
      c[1] + r[1][0] * b[0] + r[1][1] * b[1] + r[1][2] * b[2],
      c[2] + r[2][0] * b[0] + r[2][1] * b[1] + r[2][2] * b[2]
    ];
  }

  function cubeCorners(o) {
    var h = 0.5 * o.size, out = [];
    for (var k = 0; k < 8; k++) {
      out.push(toWorld(o, [k & 1 ? h : -h, k & 2 ? h : -h, k & 4 ? h : -h]));
    }
    return out;
  }

  // Pairs of corner indices joined by cube edges (they differ in one sign bit).
  var EDGES = [];
  for (var a = 0; a < 8; a++) { for (var bit = 1; bit < 8; bit <<= 1) { if (!(a & bit)) { EDGES.push([a, a | bit]); } } }

  // The views: which world axes go right (u) and up (v), and which points toward the viewer.
  var VIEWS = [
    { id: "replay-top", u: 0, v: 1, depth: 2, depthSign: 1, names: ["x", "y"] },
    { id: "replay-side", u: 0, v: 2, depth: 1, depthSign: -1, names: ["x", "z"] }
  ];

  function niceStep(span) {
    var raw = span / 6, p = Math.pow(10, Math.floor(Math.log(raw) / Math.LN10)), m = raw / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
  }

  function fmt(v) { return String(v); }

  function setup(view, replay) {
    var lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    function grow(p, r) {
      var q = [p[view.u], p[view.v]];
      for (var i = 0; i < 2; i++) { lo[i] = Math.min(lo[i], q[i] - r); hi[i] = Math.max(hi[i], q[i] + r); }
    }
    replay.frames.forEach(function (f) {
      f.arms.forEach(function (arm) { arm.forEach(function (p) { grow(p, 0); }); });
      f.fingertips.forEach(function (tip) { grow(tip.centre, tip.radius); });
      var o = f.object;
      if (o.kind === "cube") { cubeCorners(o).forEach(function (p) { grow(p, 0); }); } else { grow(o.centre, o.size); }
    });
    var w = Math.max(hi[0] - lo[0], 1e-9), h = Math.max(hi[1] - lo[1], 1e-9);
    // Keep the view between 2:1 and 1:1 (width : height) by widening the shorter side.
    if (h < 0.5 * w) { var dh = 0.5 * w - h; lo[1] -= dh / 2; hi[1] += dh / 2; h = 0.5 * w; }
    if (h > w) { var dw = h - w; lo[0] -= dw / 2; hi[0] += dw / 2; w = h; }
    var pad = 0.08 * Math.max(w, h);
    lo = [lo[0] - pad, lo[1] - pad]; hi = [hi[0] + pad, hi[1] + pad];
    // Room below and left for tick labels.
    var font = (hi[0] - lo[0]) / 40;
    var x0 = lo[0] - 3.5 * font, y0 = lo[1] - 2 * font;
    var svg = document.getElementById(view.id);
    svg.setAttribute("viewBox", [x0, -hi[1], hi[0] - x0, hi[1] - y0].join(" "));
    svg.setAttribute("preserveAspectRatio", "xMidYMid meet");
    var grid = el(svg, "g", { "class": "grid", stroke: "#e4e4e4", fill: "none" });
    var labels = el(svg, "g", { "class": "ticks", fill: "#555", "font-size": font, "font-family": "sans-serif" });
    var step = niceStep(Math.max(hi[0] - lo[0], hi[1] - lo[1]));
    for (var gx = Math.ceil(lo[0] / step) * step; gx <= hi[0]; gx += step) {
      el(grid, "line", { x1: gx, y1: -lo[1], x2: gx, y2: -hi[1], "vector-effect": "non-scaling-stroke" });
      el(labels, "text", { x: gx, y: -lo[1] + 1.3 * font, "text-anchor": "middle" }).textContent = (Math.round(gx / step) * step).toPrecision(3).replace(/\.?0+$/, "");
    }
    for (var gy = Math.ceil(lo[1] / step) * step; gy <= hi[1]; gy += step) {
      el(grid, "line", { x1: lo[0], y1: -gy, x2: hi[0], y2: -gy, "vector-effect": "non-scaling-stroke" });
      el(labels, "text", { x: lo[0] - 0.4 * font, y: -gy + 0.35 * font, "text-anchor": "end" }).textContent = (Math.round(gy / step) * step).toPrecision(3).replace(/\.?0+$/, "");
    }
    el(svg, "rect", { x: lo[0], y: -hi[1], width: hi[0] - lo[0], height: hi[1] - lo[1], fill: "none", stroke: "#999", "vector-effect": "non-scaling-stroke" });
    el(labels, "text", { x: hi[0] - 0.3 * font, y: -hi[1] + 1.2 * font, "text-anchor": "end" }).textContent =
      view.names[0] + " →, " + view.names[1] + " ↑ (" + replay.units + ")";
    view.scene = el(svg, "g", { "class": "scene" });
    view.dot = (hi[0] - lo[0]) / 150;
  }

  function draw(view, f) {
    var g = view.scene, u = view.u, v = view.v, n = 0;
    while (g.firstChild) { g.removeChild(g.firstChild); }
    function X(p) { return p[u]; }
    function Y(p) { return -p[v]; }
    var sw = { "vector-effect": "non-scaling-stroke" };
    f.arms.forEach(function (arm, i) {
      var c = PALETTE[i % PALETTE.length];
      el(g, "polyline", {
        id: view.id + "-arm-" + i, "class": "arm", fill: "none", stroke: c, "stroke-width": 3,
        "stroke-linejoin": "round", "vector-effect": "non-scaling-stroke",
        points: arm.map(function (p) { return X(p) + "," + Y(p); }).join(" ")
      });
      arm.forEach(function (p) { el(g, "circle", { "class": "joint", cx: X(p), cy: Y(p), r: view.dot, fill: c }); n++; });
    });
    var o = f.object;
    if (o.kind === "cube") {
      var cs = cubeCorners(o);
      el(g, "path", {
        id: view.id + "-object", "class": "object cube", fill: "none", stroke: "#444", "stroke-width": 2, "vector-effect": "non-scaling-stroke",
        d: EDGES.map(function (e) { return "M" + X(cs[e[0]]) + "," + Y(cs[e[0]]) + "L" + X(cs[e[1]]) + "," + Y(cs[e[1]]); }).join("")
      });
      cs.forEach(function (p, k) { el(g, "circle", { "class": "corner", "data-corner": k, cx: X(p), cy: Y(p), r: view.dot, fill: "#444" }); n++; });
    } else {
      el(g, "circle", {
        id: view.id + "-object", "class": "object ball", cx: X(o.centre), cy: Y(o.centre), r: o.size,
        fill: "#f2e6c9", "fill-opacity": 0.8, stroke: "#8a6d3b", "stroke-width": 2, "vector-effect": "non-scaling-stroke"
      });
      n++;
      // Body axes from the centre to the surface; the x axis's end carries a marker, faint when
      // it is on the far side of the ball.
      for (var j = 0; j < 3; j++) {
        var b = [0, 0, 0]; b[j] = o.size;
        var p = toWorld(o, b);
        el(g, "line", Object.assign({ "class": "body-axis", x1: X(o.centre), y1: Y(o.centre), x2: X(p), y2: Y(p), stroke: AXIS[j], "stroke-width": 2 }, sw));
        if (j === 0) {
          var near = view.depthSign * (p[view.depth] - o.centre[view.depth]) >= 0;
          el(g, "circle", { id: view.id + "-marker", "class": "marker", cx: X(p), cy: Y(p), r: 2.5 * view.dot, fill: AXIS[0], "fill-opacity": near ? 1 : 0.3 });
        }
      }
    }
    f.fingertips.forEach(function (tip, k) {
      var c = PALETTE[k % PALETTE.length];
      el(g, "circle", Object.assign({
        id: view.id + "-tip-" + k, "class": "fingertip", cx: X(tip.centre), cy: Y(tip.centre), r: tip.radius,
        fill: c, "fill-opacity": 0.45, stroke: c, "stroke-width": 1.5
      }, sw));
      n++;
    });
    return n;
  }

  try {
    var replay = JSON.parse(document.getElementById("replay-data").textContent);
    var frames = replay.frames;
    if (!frames || frames.length === 0) { throw new Error("the replay has no frames"); }
    VIEWS.forEach(function (view) { setup(view, replay); });
    var slider = document.getElementById("replay-slider");
    var button = document.getElementById("replay-play");
    var label = document.getElementById("replay-time");
    var t0 = frames[0].t, duration = frames[frames.length - 1].t - t0;
    // Play the run in 5 to 20 s of wall time.
    var wall = Math.min(Math.max(duration, 5), 20), speed = duration > 0 ? duration / wall : 0;
    var current = -1, playing = false, startWall = 0, startT = 0;

    var show = function (i) {
      i = Math.max(0, Math.min(frames.length - 1, i | 0));
      var f = frames[i], drawn = [];
      VIEWS.forEach(function (view) { drawn.push(draw(view, f)); });
      current = i;
      slider.value = String(i);
      label.textContent = "t = " + f.t.toFixed(2) + " s (frame " + (i + 1) + " of " + frames.length + ")" +
        (speed > 0 ? ", plays at ×" + speed.toPrecision(2) : "");
      status.setAttribute("data-frame", String(i));
      status.setAttribute("data-t", fmt(f.t));
      status.setAttribute("data-object", f.object.centre.map(fmt).join(","));
      status.setAttribute("data-fingertips", f.fingertips.map(function (tip) { return tip.centre.map(fmt).join(","); }).join(";"));
      status.setAttribute("data-drawn", drawn.join(","));
      status.textContent = f.note ? f.note : "";
      status.setAttribute("data-replay-ok", "true");
    };

    // Timers rather than animation frames: they also run where nothing is painted (headless).
    var tick = function () {
      if (!playing) { return; }
      var now = performance.now();
      var i = current;
      if (speed > 0) {
        var t = startT + (now - startWall) / 1000 * speed;
        while (i + 1 < frames.length && frames[i + 1].t <= t) { i++; }
      } else {
        i = Math.min(frames.length - 1, current + 1);
      }
      if (i !== current) { show(i); }
      if (current >= frames.length - 1) { pause(); return; }
      window.setTimeout(tick, 40);
    };
    var pause = function () { playing = false; button.textContent = "Play"; };
    var play = function () {
      if (current >= frames.length - 1) { show(0); }
      playing = true; button.textContent = "Pause";
      startWall = performance.now(); startT = frames[current].t;
      window.setTimeout(tick, 40);
    };
    button.addEventListener("click", function () { if (playing) { pause(); } else { play(); } });
    slider.addEventListener("input", function () { pause(); show(parseInt(slider.value, 10)); });
    var fromHash = function () {
      var m = /frame=(\d+)/.exec(window.location.hash);
      return m ? parseInt(m[1], 10) : 0;
    };
    window.addEventListener("hashchange", function () { pause(); show(fromHash()); });
    show(fromHash());
    // A link to a frame shows the player.
    // `#frame=N&play` also starts playing.
    if (/(^#|&)play\b/.test(window.location.hash)) { play(); }
    var toPlayer = function () { document.getElementById("replay").scrollIntoView(); };
    if (/frame=/.test(window.location.hash)) {
      toPlayer();
      // Again once the figures above have loaded and moved it.
      window.addEventListener("load", toPlayer);
    }
  } catch (e) {
    fail(e);
    throw e;
  }
})();
