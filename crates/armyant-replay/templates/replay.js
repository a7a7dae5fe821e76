// armyant replay: draws what the run recorded (the embedded JSON); it
// computes no world, only where recorded numbers go on the canvas.
(function () {
  "use strict";
  var D = JSON.parse(document.getElementById("replay-data").textContent);
  var canvas = document.getElementById("world");
  var ctx = canvas.getContext("2d");
  var W = D.canvas[0], H = D.canvas[1], M = D.margin;
  canvas.width = W; canvas.height = H;
  canvas.style.width = W + "px"; canvas.style.height = H + "px";
  var v = D.view;
  var S = Math.min((W - 2 * M) / (v[2] - v[0]), (H - 2 * M) / (v[3] - v[1]));
  var OX = M + ((W - 2 * M) - S * (v[2] - v[0])) / 2;
  var OY = M + ((H - 2 * M) - S * (v[3] - v[1])) / 2;
  function px(x) { return OX + S * (x - v[0]); }
  function py(y) { return H - (OY + S * (y - v[1])); }
  var N = D.frames;
  var cur = 0, timer = null;
  var seek = document.getElementById("seek");
  seek.max = String(Math.max(0, N - 1));
  var legend = D.legend || [];
  var marksAt = {};
  (D.marks || []).forEach(function (m) { (marksAt[m.frame] = marksAt[m.frame] || []).push(m); });

  document.getElementById("title").textContent = D.title;
  document.getElementById("description").textContent = D.description || "";
  document.getElementById("episode").textContent = (D.episode || "") +
    " — " + N + " frames" + (D.stride > 1 ? " (every " + D.stride + "th recorded step)" : " (every recorded step)") +
    (D.units ? "; units: " + D.units : "");
  document.getElementById("legend-title").textContent = legend.length ? D.legend_title : "";
  var ul = document.getElementById("legend");
  legend.forEach(function (l) {
    var li = document.createElement("li");
    var i = document.createElement("i"); i.style.background = l.colour;
    li.appendChild(i); li.appendChild(document.createTextNode(l.label));
    ul.appendChild(li);
  });
  var notes = [];
  if (!D.world_json) notes.push("This run folder has no world.json: no obstacles drawn.");
  if (D.sensors.some(function (s) { return s.kind === "sector" && s.range > 500; }))
    notes.push("Long-range goal sectors are drawn shortened.");
  if (D.family === "trials" || D.family === "dlcs")
    notes.push("Step k: the pose after step k and what the detectors sense there; the treads commanded at step k, its payoff and the rule that posted the command (steps.csv).");
  document.getElementById("note").textContent = notes.join(" ");
  var bar = document.getElementById("marks-bar");
  (D.marks || []).forEach(function (m) {
    var s = document.createElement("span");
    s.style.left = (N > 1 ? (m.frame / (N - 1)) * 100 : 0) + "%";
    s.title = "step " + m.step + ": " + m.text;
    bar.appendChild(s);
  });

  function shapePath(s) {
    ctx.beginPath();
    if (s.type === "circle") {
      ctx.arc(px(s.x), py(s.y), s.radius * S, 0, 2 * Math.PI);
    } else if (s.type === "ellipse") {
      ctx.ellipse(px(s.x), py(s.y), s.rx * S, s.ry * S, -(s.angle || 0), 0, 2 * Math.PI);
    } else if (s.type === "rect") {
      var c = Math.cos(s.angle || 0), n = Math.sin(s.angle || 0);
      [[-1, -1], [1, -1], [1, 1], [-1, 1]].forEach(function (k, i) {
        var u = k[0] * s.half_width, w = k[1] * s.half_height;
        var X = px(s.x + u * c - w * n), Y = py(s.y + u * n + w * c);
        if (i === 0) ctx.moveTo(X, Y); else ctx.lineTo(X, Y);
      });
      ctx.closePath();
    } else if (s.type === "wall") {
      ctx.moveTo(px(s.x1), py(s.y1)); ctx.lineTo(px(s.x2), py(s.y2));
    }
  }

  function drawWorld() {
    ctx.fillStyle = "#ffffff"; ctx.fillRect(0, 0, W, H);
    if (D.lane && D.lane.centre) {
      ctx.lineJoin = "round"; ctx.lineCap = "round";
      ctx.strokeStyle = "#e6e6d8"; ctx.lineWidth = Math.max(2, 2 * D.lane.half_width * S);
      ctx.beginPath();
      D.lane.centre.forEach(function (p, i) { if (i === 0) ctx.moveTo(px(p[0]), py(p[1])); else ctx.lineTo(px(p[0]), py(p[1])); });
      ctx.stroke();
      ctx.strokeStyle = "#b0b0a0"; ctx.lineWidth = 1; ctx.setLineDash([4, 4]);
      ctx.stroke(); ctx.setLineDash([]);
    }
    if (D.arena && D.arena.kind === "circle") {
      ctx.beginPath(); ctx.arc(px(D.arena.x), py(D.arena.y), D.arena.radius * S, 0, 2 * Math.PI);
      ctx.strokeStyle = "#333"; ctx.lineWidth = 2; ctx.stroke();
    }
    (D.beacons || []).forEach(function (b) {
      ctx.beginPath(); ctx.moveTo(px(b.x), py(b.y) - 9); ctx.lineTo(px(b.x) + 8, py(b.y) + 6); ctx.lineTo(px(b.x) - 8, py(b.y) + 6); ctx.closePath();
      ctx.fillStyle = "#ff5722"; ctx.fill();
    });
    if (D.bounds) {
      var b = D.bounds;
      ctx.strokeStyle = "#333"; ctx.lineWidth = 2;
      ctx.strokeRect(px(b[0]), py(b[3]), (b[2] - b[0]) * S, (b[3] - b[1]) * S);
    }
    D.shapes.forEach(function (s) {
      shapePath(s);
      if (s.type === "wall") { ctx.strokeStyle = "#444"; ctx.lineWidth = 3; ctx.stroke(); }
      else { ctx.fillStyle = "#9aa0a6"; ctx.fill(); ctx.strokeStyle = "#5f6368"; ctx.lineWidth = 1; ctx.stroke(); }
    });
    D.goals.forEach(function (g) {
      ctx.beginPath(); ctx.arc(px(g.x), py(g.y), Math.max(4, (g.radius || 0) * S), 0, 2 * Math.PI);
      ctx.fillStyle = "rgba(255, 200, 0, 0.35)"; ctx.fill();
      ctx.strokeStyle = "#b8860b"; ctx.lineWidth = 2; ctx.stroke();
    });
    D.starts.forEach(function (s) {
      ctx.beginPath(); ctx.arc(px(s.x), py(s.y), Math.max(3, (s.jitter || 0) * S), 0, 2 * Math.PI);
      ctx.strokeStyle = "rgba(0, 0, 0, 0.25)"; ctx.setLineDash([3, 3]); ctx.lineWidth = 1; ctx.stroke(); ctx.setLineDash([]);
    });
  }

  function keyColour(r, j) {
    if (!r.key) return r.colour;
    var k = r.key[j];
    return k >= 0 && legend[k] ? legend[k].colour : "#bbbbbb";
  }

  function drawTrail(r, j) {
    ctx.lineWidth = 2; ctx.lineJoin = "round";
    var col = null;
    for (var i = 1; i <= j; i++) {
      var c = keyColour(r, i);
      if (c !== col) {
        if (col !== null) ctx.stroke();
        col = c; ctx.strokeStyle = c; ctx.beginPath(); ctx.moveTo(px(r.x[i - 1]), py(r.y[i - 1]));
      }
      ctx.lineTo(px(r.x[i]), py(r.y[i]));
    }
    if (col !== null) ctx.stroke();
  }

  function drawSensors(r, j) {
    if (!r.sense || !r.th) return;
    var th = r.th[j];
    if (th === null || th === undefined) return;
    var x = r.x[j], y = r.y[j], vals = r.sense[j];
    var shortest = Infinity;
    D.sensors.forEach(function (s) { if (s.range < shortest) shortest = s.range; });
    D.sensors.forEach(function (s, k) {
      var val = vals[k];
      if (val === undefined || val === null) return;
      var ox = x, oy = y;
      if (s.mount === "front" && D.body && D.body.wheelbase) {
        ox += 0.5 * D.body.wheelbase * Math.cos(th); oy += 0.5 * D.body.wheelbase * Math.sin(th);
      }
      if (s.kind === "sector") {
        var rr = s.draw_range || (s.range > 500 ? Math.min(s.range, 1.5 * shortest) : s.range);
        var lit = val > 0.5;
        var a0 = th + s.center - s.half_width, a1 = th + s.center + s.half_width;
        ctx.beginPath(); ctx.moveTo(px(ox), py(oy));
        ctx.arc(px(ox), py(oy), rr * S, -a0, -a1, true); ctx.closePath();
        var goal = s.detects === "goal" || s.detects === "beacon";
        ctx.fillStyle = lit ? (goal ? "rgba(255, 170, 0, 0.35)" : "rgba(220, 0, 0, 0.35)") : "rgba(0, 0, 0, 0.03)";
        ctx.fill();
        ctx.strokeStyle = lit ? (goal ? "rgba(200, 120, 0, 0.8)" : "rgba(200, 0, 0, 0.8)") : "rgba(0, 0, 0, 0.12)";
        ctx.lineWidth = 1; ctx.stroke();
      } else if (s.kind === "sonar") {
        if (s.offset) { ox += s.offset * Math.cos(th + s.center); oy += s.offset * Math.sin(th + s.center); }
        var d = Math.min(val * (s.scale || 1), s.range), hit = val * (s.scale || 1) < s.range - 1e-9;
        var a = th + s.center;
        ctx.beginPath(); ctx.moveTo(px(ox), py(oy));
        ctx.lineTo(px(ox + d * Math.cos(a)), py(oy + d * Math.sin(a)));
        ctx.strokeStyle = hit ? "rgba(220, 0, 0, 0.85)" : "rgba(0, 0, 0, 0.15)";
        ctx.lineWidth = hit ? 2 : 1; ctx.stroke();
      }
    });
  }

  function drawRobot(r, j) {
    var x = px(r.x[j]), y = py(r.y[j]);
    var rad = Math.max(6, r.radius * S);
    ctx.beginPath(); ctx.arc(x, y, rad, 0, 2 * Math.PI);
    ctx.fillStyle = r.colour; ctx.fill();
    ctx.lineWidth = 2; ctx.strokeStyle = r.key ? keyColour(r, j) : "#000"; ctx.stroke();
    if (r.th && r.th[j] !== null && r.th[j] !== undefined) {
      var c = Math.cos(r.th[j]), s = Math.sin(r.th[j]);
      ctx.beginPath(); ctx.moveTo(x + 0.5 * rad * c, y - 0.5 * rad * s);
      ctx.lineTo(x + 1.8 * rad * c, y - 1.8 * rad * s);
      ctx.strokeStyle = "#000"; ctx.lineWidth = 2; ctx.stroke();
    }
  }

  function drawMarks(j) {
    for (var f = Math.max(0, j - 3); f <= j; f++) {
      (marksAt[f] || []).forEach(function (m) {
        var to = D.robots[m.robot];
        D.robots.forEach(function (from, k) {
          if (k === m.robot) return;
          ctx.beginPath(); ctx.moveTo(px(from.x[j]), py(from.y[j])); ctx.lineTo(px(to.x[j]), py(to.y[j]));
          ctx.strokeStyle = "rgba(255, 120, 0, 0.9)"; ctx.lineWidth = 3; ctx.setLineDash([6, 4]); ctx.stroke(); ctx.setLineDash([]);
        });
        ctx.beginPath(); ctx.arc(px(to.x[j]), py(to.y[j]), 14, 0, 2 * Math.PI);
        ctx.strokeStyle = "rgba(255, 120, 0, 0.9)"; ctx.lineWidth = 2; ctx.stroke();
      });
    }
  }

  var robotsDiv = document.getElementById("robots");
  var cells = D.robots.map(function (r) {
    var div = document.createElement("div"); div.className = "robot"; div.style.borderColor = r.colour;
    var b = document.createElement("b"); b.textContent = r.name; div.appendChild(b);
    var dl = document.createElement("dl");
    var pos = document.createElement("dd");
    var dt = document.createElement("dt"); dt.textContent = "pose (x, y, θ)"; dl.appendChild(dt); dl.appendChild(pos);
    var dds = r.fields.map(function (f) {
      var t = document.createElement("dt"); t.textContent = f.name;
      var d = document.createElement("dd"); dl.appendChild(t); dl.appendChild(d); return d;
    });
    div.appendChild(dl); robotsDiv.appendChild(div);
    return { pos: pos, dds: dds };
  });
  var events = document.getElementById("events");

  function fmt(n) { return n === null || n === undefined ? "—" : (Math.round(n * 1000) / 1000).toString(); }

  function draw(j) {
    drawWorld();
    D.robots.forEach(function (r) { drawTrail(r, j); });
    D.robots.forEach(function (r) { drawSensors(r, j); });
    drawMarks(j);
    D.robots.forEach(function (r) { drawRobot(r, j); });
    document.getElementById("step-no").textContent = D.steps[j] + " (frame " + (j + 1) + " of " + N + ")";
    document.getElementById("frame").textContent = (j + 1) + " / " + N;
    D.robots.forEach(function (r, k) {
      var done = D.steps[j] >= r.rows - 1 && D.steps[j] > 0 ? " (finished)" : "";
      cells[k].pos.textContent = fmt(r.x[j]) + ", " + fmt(r.y[j]) + ", " + (r.th ? fmt(r.th[j]) : "—") + done;
      r.fields.forEach(function (f, i) { cells[k].dds[i].textContent = f.values[j] === "" ? "—" : f.values[j]; });
    });
    events.textContent = "";
    var shown = (D.marks || []).filter(function (m) { return m.frame <= j; }).slice(-20);
    shown.forEach(function (m) {
      var li = document.createElement("li"); li.textContent = "step " + m.step + ": " + m.text; events.appendChild(li);
    });
  }

  function go(j) {
    cur = Math.max(0, Math.min(N - 1, j));
    seek.value = String(cur);
    draw(cur);
  }
  function stop() { if (timer !== null) { clearInterval(timer); timer = null; } document.getElementById("play").textContent = "play"; }
  function play() {
    if (timer !== null) { stop(); return; }
    if (cur >= N - 1) go(0);
    document.getElementById("play").textContent = "pause";
    timer = setInterval(function () {
      var sp = parseInt(document.getElementById("speed").value, 10) || 1;
      if (cur >= N - 1) { stop(); return; }
      go(cur + sp);
    }, 40);
  }
  document.getElementById("play").addEventListener("click", play);
  document.getElementById("step").addEventListener("click", function () { stop(); go(cur + 1); });
  document.getElementById("back").addEventListener("click", function () { stop(); go(cur - 1); });
  seek.addEventListener("input", function () { go(parseInt(seek.value, 10) || 0); });
  document.addEventListener("keydown", function (e) {
    if (e.key === " ") { e.preventDefault(); play(); }
    else if (e.key === "ArrowRight") { stop(); go(cur + 1); }
    else if (e.key === "ArrowLeft") { stop(); go(cur - 1); }
  });

  window.armyantReplay = {
    data: D,
    frames: N,
    seek: function (j) { stop(); go(j); return cur; },
    frame: function () { return cur; },
    toPixel: function (x, y) { return [px(x), py(y)]; }
  };
  if (N > 0) go(0);
  // Milliseconds from the start of navigation to the first frame drawn.
  window.armyantReplay.readyAt = performance.now();
  document.body.setAttribute("data-ready", "1");
})();
