// report.html's figures: time series and histograms with uPlot (drag to
// zoom, double-click to reset, hover for values), X-Y plots on a canvas of
// our own (drag a box to zoom, double-click to reset, hover for the nearest
// point), and the 3D approach with three.js (drag to turn, wheel to zoom,
// slider or play to scrub in time). Data: the JSON in #rvd-data, made by
// tools/report_html.py from the folder's files. At the end the page writes
// what it drew and every problem met into #rvd-selfcheck.
(function () {
  "use strict";
  var DATA = JSON.parse(document.getElementById("rvd-data").textContent);
  var COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2",
                "#7f7f7f", "#bcbd22", "#17becf", "#d62728"];
  var BAD = "#d62728";
  var check = { figures: {}, view3d: null };

  function plotWidth(el) { return Math.max(320, Math.min(1100, el.clientWidth || 900)); }
  function fmtNum(v) {
    if (v === null || v === undefined || !isFinite(v)) return "n/a";
    var a = Math.abs(v);
    return (a !== 0 && (a < 1e-3 || a >= 1e6)) ? v.toExponential(3) : String(+v.toPrecision(5));
  }

  // ------------------------------------------------------------ uPlot
  function timeSeries(fig, el) {
    var data = [fig.x];
    var series = [{ label: "time [s]", value: function (u, v) { return fmtNum(v); } }];
    fig.series.forEach(function (s, i) {
      var vals = s.values;
      if (fig.log) vals = vals.map(function (v) { return v !== null && v > 0 ? v : null; });
      data.push(vals);
      series.push({ label: s.label, stroke: COLORS[i % COLORS.length], width: 1.2,
                    spanGaps: false, value: function (u, v) { return fmtNum(v); } });
    });
    var opts = {
      width: plotWidth(el), height: 280, series: series,
      scales: { x: { time: false }, y: fig.log ? { distr: 3 } : {} },
      axes: [{ label: "time [s]" }, { label: fig.ylabel, size: 70 }],
      cursor: { drag: { x: true, y: false } },
    };
    new uPlot(opts, data, el);
    return fig.x.length * fig.series.length;
  }

  function histogram(fig, el) {
    var data = [fig.x];
    var series = [{ label: fig.xlabel, value: function (u, v) { return fmtNum(v); } }];
    var bars = uPlot.paths.bars({ size: [0.9, Infinity], align: 0 });
    fig.series.forEach(function (s, i) {
      var c = i === 1 ? BAD : COLORS[0];
      data.push(s.values);
      series.push({ label: s.label, stroke: c, fill: c + "99", paths: bars, points: { show: false } });
    });
    var marks = fig.marks || [];
    var opts = {
      width: plotWidth(el), height: 260, series: series,
      scales: { x: { time: false, range: function (u, lo, hi) {
        var all = fig.x.concat(marks.map(function (m) { return m[1]; }));
        var a = Math.min.apply(null, all) - fig.width, b = Math.max.apply(null, all) + fig.width;
        return [a, b]; } } },
      axes: [{ label: fig.xlabel }, { label: "runs" }],
      hooks: { draw: [function (u) {
        var ctx = u.ctx; ctx.save(); ctx.strokeStyle = "#000"; ctx.setLineDash([6, 4]);
        marks.forEach(function (m) {
          var px = u.valToPos(m[1], "x", true);
          ctx.beginPath(); ctx.moveTo(px, u.bbox.top); ctx.lineTo(px, u.bbox.top + u.bbox.height); ctx.stroke();
        });
        ctx.restore();
      }] },
    };
    new uPlot(opts, data, el);
    return fig.x.length * fig.series.length;
  }

  // ------------------------------------------------------------ X-Y canvas plot
  function niceTicks(lo, hi, n) {
    var span = hi - lo; if (!(span > 0)) return [lo];
    var step = Math.pow(10, Math.floor(Math.log10(span / n)));
    var err = span / n / step;
    step *= err >= 7.5 ? 10 : err >= 3.5 ? 5 : err >= 1.5 ? 2 : 1;
    var out = [];
    for (var v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
    return out;
  }

  function xyPlot(fig, el) {
    var W = plotWidth(el), H = 380, M = { l: 75, r: 15, t: 10, b: 45 };
    var dpr = window.devicePixelRatio || 1;
    var canvas = document.createElement("canvas");
    canvas.width = W * dpr; canvas.height = H * dpr;
    canvas.style.width = W + "px"; canvas.style.height = H + "px";
    var tip = document.createElement("div"); tip.className = "tip";
    var legend = document.createElement("div"); legend.className = "legend";
    el.appendChild(canvas); el.appendChild(tip); el.appendChild(legend);
    var ctx = canvas.getContext("2d");
    var count = 0, xs = [], ys = [];
    fig.lines.forEach(function (l) { l.x.forEach(function (v, i) { if (v !== null && l.y[i] !== null) { xs.push(v); ys.push(l.y[i]); count++; } }); });
    fig.points.forEach(function (p) { if (p.x !== null && p.y !== null) { xs.push(p.x); ys.push(p.y); count++; } });
    fig.boxes.forEach(function (b) { xs.push(b.x0, b.x1); ys.push(b.y0, b.y1); });
    function ext(a) { var lo = Math.min.apply(null, a), hi = Math.max.apply(null, a);
      if (!(hi > lo)) { lo -= 1; hi += 1; } var p = (hi - lo) * 0.04; return [lo - p, hi + p]; }
    var full = { x: ext(xs), y: ext(ys) }, view = { x: full.x.slice(), y: full.y.slice() };
    function px(v) { return M.l + (v - view.x[0]) / (view.x[1] - view.x[0]) * (W - M.l - M.r); }
    function py(v) { var f = (v - view.y[0]) / (view.y[1] - view.y[0]);
      return fig.invert_y ? M.t + f * (H - M.t - M.b) : H - M.b - f * (H - M.t - M.b); }
    function colorOf(item, i) { return item.bad ? BAD : (fig.lines.length > 12 ? COLORS[0] : COLORS[i % COLORS.length]); }
    function draw() {
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      ctx.clearRect(0, 0, W, H);
      ctx.font = "11px sans-serif"; ctx.fillStyle = "#333"; ctx.strokeStyle = "#ddd"; ctx.lineWidth = 1;
      niceTicks(view.x[0], view.x[1], 8).forEach(function (v) {
        var x = px(v); ctx.beginPath(); ctx.moveTo(x, M.t); ctx.lineTo(x, H - M.b); ctx.stroke();
        ctx.textAlign = "center"; ctx.fillText(fmtNum(v), x, H - M.b + 14); });
      niceTicks(view.y[0], view.y[1], 6).forEach(function (v) {
        var y = py(v); ctx.beginPath(); ctx.moveTo(M.l, y); ctx.lineTo(W - M.r, y); ctx.stroke();
        ctx.textAlign = "right"; ctx.fillText(fmtNum(v), M.l - 5, y + 4); });
      ctx.textAlign = "center"; ctx.fillText(fig.xlabel, (M.l + W - M.r) / 2, H - 8);
      ctx.save(); ctx.translate(14, (M.t + H - M.b) / 2); ctx.rotate(-Math.PI / 2); ctx.fillText(fig.ylabel, 0, 0); ctx.restore();
      ctx.save(); ctx.beginPath(); ctx.rect(M.l, M.t, W - M.l - M.r, H - M.t - M.b); ctx.clip();
      var many = fig.lines.length > 12;
      fig.lines.forEach(function (l, i) {
        ctx.strokeStyle = colorOf(l, i); ctx.globalAlpha = many ? 0.45 : 1; ctx.lineWidth = many ? 0.8 : 1.4;
        ctx.beginPath(); var pen = false;
        for (var k = 0; k < l.x.length; k++) {
          if (l.x[k] === null || l.y[k] === null) { pen = false; continue; }
          var X = px(l.x[k]), Y = py(l.y[k]);
          if (pen) ctx.lineTo(X, Y); else { ctx.moveTo(X, Y); pen = true; }
        }
        ctx.stroke();
      });
      ctx.globalAlpha = 1;
      fig.boxes.forEach(function (b) {
        ctx.strokeStyle = "#000"; ctx.setLineDash([6, 4]); ctx.lineWidth = 1;
        ctx.strokeRect(px(b.x0), py(b.y0), px(b.x1) - px(b.x0), py(b.y1) - py(b.y0)); ctx.setLineDash([]);
      });
      var label = fig.points.length <= 12;
      fig.points.forEach(function (p) {
        if (p.x === null || p.y === null) return;
        ctx.fillStyle = p.bad ? BAD : (label ? "#000" : COLORS[0]);
        ctx.beginPath(); ctx.arc(px(p.x), py(p.y), 3.2, 0, 2 * Math.PI); ctx.fill();
        if (label) { ctx.textAlign = "left"; ctx.fillText(p.label, px(p.x) + 5, py(p.y) - 6); }
      });
      ctx.restore();
      ctx.strokeStyle = "#888"; ctx.strokeRect(M.l, M.t, W - M.l - M.r, H - M.t - M.b);
    }
    draw();
    // Legend (lines only, at most 12 named).
    if (fig.lines.length && fig.lines.length <= 12) {
      legend.innerHTML = fig.lines.map(function (l, i) {
        return "<span><i style='background:" + colorOf(l, i) + "'></i>" + l.label.replace(/</g, "&lt;") + "</span>";
      }).join("");
    } else if (fig.lines.length) {
      legend.textContent = fig.lines.length + " runs (blue docked, red not docked)";
    }
    // Zoom by a dragged box, reset by a double click; hover: nearest point.
    var start = null;
    function inv(e) { var r = canvas.getBoundingClientRect(); var X = e.clientX - r.left, Y = e.clientY - r.top;
      var fx = (X - M.l) / (W - M.l - M.r), fy = (Y - M.t) / (H - M.t - M.b);
      return { X: X, Y: Y, x: view.x[0] + fx * (view.x[1] - view.x[0]),
               y: fig.invert_y ? view.y[0] + fy * (view.y[1] - view.y[0]) : view.y[1] - fy * (view.y[1] - view.y[0]) }; }
    canvas.addEventListener("mousedown", function (e) { start = inv(e); });
    canvas.addEventListener("mouseup", function (e) {
      var end = inv(e);
      if (start && Math.abs(end.X - start.X) > 5 && Math.abs(end.Y - start.Y) > 5) {
        view.x = [Math.min(start.x, end.x), Math.max(start.x, end.x)];
        view.y = [Math.min(start.y, end.y), Math.max(start.y, end.y)];
        draw();
      }
      start = null;
    });
    canvas.addEventListener("dblclick", function () { view = { x: full.x.slice(), y: full.y.slice() }; draw(); });
    canvas.addEventListener("mousemove", function (e) {
      var m = inv(e), best = null, bd = 400;
      function test(label, x, y) { if (x === null || y === null) return;
        var d = Math.pow(px(x) - m.X, 2) + Math.pow(py(y) - m.Y, 2); if (d < bd) { bd = d; best = [label, x, y]; } }
      fig.lines.forEach(function (l) { for (var k = 0; k < l.x.length; k++) test(l.label, l.x[k], l.y[k]); });
      fig.points.forEach(function (p) { test(p.label, p.x, p.y); });
      if (best) { tip.style.display = "block"; tip.style.left = (m.X + 12) + "px"; tip.style.top = (m.Y + 12) + "px";
        tip.textContent = best[0] + ": " + fmtNum(best[1]) + ", " + fmtNum(best[2]); }
      else tip.style.display = "none";
    });
    canvas.addEventListener("mouseleave", function () { tip.style.display = "none"; });
    return count;
  }

  // ------------------------------------------------------------ 3D approach
  function view3d(v, el) {
    var W = plotWidth(el), H = 480;
    var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(W, H);
    renderer.setClearColor(0xf4f6fa);
    el.appendChild(renderer.domElement);
    var scene = new THREE.Scene();
    scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    var sun = new THREE.DirectionalLight(0xffffff, 0.8); sun.position.set(1, 2, 3); scene.add(sun);
    // Hill frame (x V-bar, y H-bar, z R-bar towards Earth) into three.js' y-up
    // world: x -> x, y -> z, z -> -y (a rotation: R-bar is drawn downwards).
    var hill = new THREE.Group();
    hill.matrixAutoUpdate = false;
    hill.matrix.set(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
    scene.add(hill);
    // Target: a 4 m body at the origin with its port and the docking axis.
    var target = new THREE.Group();
    target.add(new THREE.Mesh(new THREE.BoxGeometry(3.0, 3.0, 3.0), new THREE.MeshLambertMaterial({ color: 0x8899aa })));
    var port = v.port_T_m || [0, 0, 0];
    var ring = new THREE.Mesh(new THREE.TorusGeometry(0.5, 0.08, 8, 24), new THREE.MeshLambertMaterial({ color: 0xcc8800 }));
    ring.position.set(port[0], port[1], port[2]); ring.rotation.y = Math.PI / 2; target.add(ring);
    var axisLen = (v.corridor && v.corridor.range_m) || 30;
    target.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints([
      new THREE.Vector3(port[0], port[1], port[2]), new THREE.Vector3(port[0] - axisLen * 1.5, port[1], port[2])]),
      new THREE.LineDashedMaterial({ color: 0xcc8800, dashSize: 1, gapSize: 0.5 })));
    // Corridor: a cone of half-angle a opening from radius r at the port.
    var c = v.corridor || {};
    if (c.range_m && c.half_angle_deg !== null && c.radius_m !== null) {
      var r1 = c.radius_m + c.range_m * Math.tan(c.half_angle_deg * Math.PI / 180);
      var cone = new THREE.Mesh(new THREE.CylinderGeometry(r1, c.radius_m, c.range_m, 32, 1, true),
        new THREE.MeshBasicMaterial({ color: 0x2ca02c, transparent: true, opacity: 0.15, side: THREE.DoubleSide, depthWrite: false }));
      cone.rotation.z = Math.PI / 2; // the cylinder's y axis onto -x
      cone.position.set(port[0] - c.range_m / 2, port[1], port[2]);
      target.add(cone);
      var edges = new THREE.LineSegments(new THREE.EdgesGeometry(cone.geometry, 30), new THREE.LineBasicMaterial({ color: 0x2ca02c }));
      edges.position.copy(cone.position); edges.rotation.copy(cone.rotation);
      target.add(edges);
    }
    hill.add(target);
    // Chaser: a 2.5 m body, its docking probe on body +x.
    var chaser = new THREE.Group();
    chaser.add(new THREE.Mesh(new THREE.BoxGeometry(2.5, 2.0, 2.0), new THREE.MeshLambertMaterial({ color: 0x3366cc })));
    var probe = new THREE.Mesh(new THREE.CylinderGeometry(0.08, 0.08, 1.0, 8), new THREE.MeshLambertMaterial({ color: 0xcc3333 }));
    probe.rotation.z = Math.PI / 2; probe.position.x = 1.75; chaser.add(probe);
    chaser.add(new THREE.AxesHelper(3));
    hill.add(chaser);
    // Trajectory.
    var pts = [];
    for (var i = 0; i < v.t.length; i++) pts.push(new THREE.Vector3(v.r[0][i], v.r[1][i], v.r[2][i]));
    hill.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color: 0x1f77b4 })));
    Object.keys(v.waypoints || {}).forEach(function (k) {
      var w = v.waypoints[k];
      var m = new THREE.Mesh(new THREE.SphereGeometry(1, 12, 8), new THREE.MeshBasicMaterial({ color: 0x000000 }));
      m.position.set(w[0], w[1], w[2]); m.userData.waypoint = true; hill.add(m);
    });
    var camera = new THREE.PerspectiveCamera(45, W / H, 0.05, 1e6);
    var orbit = { az: -0.7, el: 0.35, dist: 60 };
    var ui = document.createElement("div"); ui.className = "ui3d";
    ui.innerHTML = "<button type='button'>play</button> <input type='range' min='0' max='" + (v.t.length - 1) +
      "' value='" + (v.t.length - 1) + "'> <span class='t'></span> <label><input type='checkbox' checked> follow the chaser</label>" +
      " <span class='hint'>drag: turn, wheel: zoom</span><div class='hint'>grey: target, orange: its docking port and" +
      " axis, green: the safety corridor; blue: chaser (red: its probe on body +x; body axes x red, y green, z blue)," +
      " its trajectory in blue, waypoints black. Hill frame: V-bar to the right, R-bar (towards Earth) down.</div>";
    el.appendChild(ui);
    var slider = ui.querySelector("input[type=range]"), label = ui.querySelector(".t");
    var follow = ui.querySelector("input[type=checkbox]"), play = ui.querySelector("button");
    var rpy = v.target_rpy_deg || [];
    function frame(k) {
      chaser.position.set(v.r[0][k], v.r[1][k], v.r[2][k]);
      chaser.quaternion.set(v.q[1][k], v.q[2][k], v.q[3][k], v.q[0][k]).normalize();
      if (rpy[0]) target.rotation.set(rpy[0][k] * Math.PI / 180, rpy[1][k] * Math.PI / 180, rpy[2][k] * Math.PI / 180, "ZYX");
      var range = Math.sqrt(v.r[0][k] * v.r[0][k] + v.r[1][k] * v.r[1][k] + v.r[2][k] * v.r[2][k]);
      label.textContent = "t = " + fmtNum(v.t[k]) + " s, range " + fmtNum(range) + " m";
      var s = Math.max(0.3, range / 80);  // keep the waypoints visible at any scale
      hill.children.forEach(function (o) { if (o.userData.waypoint) o.scale.setScalar(s); });
      render();
    }
    function render() {
      var focus = new THREE.Vector3();
      if (follow.checked) { chaser.updateMatrixWorld(true); chaser.getWorldPosition(focus); focus.multiplyScalar(0.5); }
      camera.position.set(focus.x + orbit.dist * Math.cos(orbit.el) * Math.sin(orbit.az),
                          focus.y + orbit.dist * Math.sin(orbit.el),
                          focus.z + orbit.dist * Math.cos(orbit.el) * Math.cos(orbit.az));
      camera.lookAt(focus);
      renderer.render(scene, camera);
    }
    slider.addEventListener("input", function () { frame(+slider.value); });
    follow.addEventListener("change", render);
    var timer = null;
    play.addEventListener("click", function () {
      if (timer) { clearInterval(timer); timer = null; play.textContent = "play"; return; }
      if (+slider.value >= v.t.length - 1) slider.value = 0;
      play.textContent = "pause";
      timer = setInterval(function () {
        var k = Math.min(v.t.length - 1, +slider.value + Math.max(1, Math.round(v.t.length / 600)));
        slider.value = k; frame(k);
        if (k >= v.t.length - 1) { clearInterval(timer); timer = null; play.textContent = "play"; }
      }, 30);
    });
    var drag = null;
    renderer.domElement.addEventListener("mousedown", function (e) { drag = [e.clientX, e.clientY]; });
    window.addEventListener("mouseup", function () { drag = null; });
    window.addEventListener("mousemove", function (e) {
      if (!drag) return;
      orbit.az -= (e.clientX - drag[0]) * 0.01;
      orbit.el = Math.max(-1.5, Math.min(1.5, orbit.el + (e.clientY - drag[1]) * 0.01));
      drag = [e.clientX, e.clientY]; render();
    });
    renderer.domElement.addEventListener("wheel", function (e) {
      e.preventDefault(); orbit.dist = Math.max(2, Math.min(2e5, orbit.dist * Math.exp(e.deltaY * 0.001))); render();
    }, { passive: false });
    frame(v.t.length - 1);
    var gl = renderer.getContext();
    var px = new Uint8Array(4);
    gl.readPixels(Math.floor(gl.drawingBufferWidth / 2), Math.floor(gl.drawingBufferHeight / 2), 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    return { frames: v.t.length, renderer: gl.getParameter(gl.VERSION), center_rgba: Array.prototype.slice.call(px) };
  }

  // ------------------------------------------------------------ run everything
  (DATA.figures || []).forEach(function (fig) {
    var box = document.getElementById("fig-" + fig.id);
    var el = box && box.querySelector(".plot");
    try {
      if (!el) throw new Error("no element for figure " + fig.id);
      var n = fig.kind === "ts" ? timeSeries(fig, el) : fig.kind === "hist" ? histogram(fig, el) : xyPlot(fig, el);
      box.setAttribute("data-rendered", String(n));
      check.figures[fig.id] = n;
    } catch (e) {
      window.__rvdProblems.push("figure " + fig.id + ": " + e);
      if (box) box.setAttribute("data-error", String(e));
    }
  });
  if (DATA.view3d) {
    var el3 = document.getElementById("view3d");
    try {
      if (typeof THREE === "undefined") throw new Error("three.js missing");
      check.view3d = view3d(DATA.view3d, el3);
      el3.setAttribute("data-rendered", String(check.view3d.frames));
    } catch (e) {
      window.__rvdProblems.push("view3d: " + e);
      el3.setAttribute("data-error", String(e));
      el3.textContent = "The 3D view needs WebGL: " + e;
    }
  }
  // Hover text: where each number comes from.
  Array.prototype.forEach.call(document.querySelectorAll("[data-json-path]"), function (n) {
    if (!n.title) n.title = n.getAttribute("data-json-path");
  });
  var out = document.createElement("pre");
  out.id = "rvd-selfcheck";
  out.setAttribute("data-problems", String(window.__rvdProblems.length));
  out.textContent = JSON.stringify({ problems: window.__rvdProblems, figures: check.figures, view3d: check.view3d });
  document.body.appendChild(out);
})();
