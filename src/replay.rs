//! The 3D replay: one self-contained HTML file (inline CSS and JavaScript, no network access,
//! no external scripts, no WebGL) that draws a rollout on a 2D canvas with its own perspective
//! projection: the frame's edges, the moving mass, the springs or strings, and the ground, with
//! play/pause, a time slider, a speed control, camera orbit (drag) and zoom (wheel), a camera
//! that follows the frame, and an overlay with time, face index and roll angle.
//!
//! The page reads an initial state from the URL hash: `replay.html#t=2.5` opens paused at
//! t = 2.5 s (clamped to the trajectory); `play=1` plays from there, `speed=2` sets the speed,
//! `follow=0` fixes the camera on the whole trajectory, `az=DEG`, `el=DEG` and `zoom=X` set the
//! camera. Without `t` it plays from the start.
//!
//! [`scene_from_rollout`] builds the scene of a recorded rollout; [`replay_html`] writes the page.

use polyroll_model::suspension::Suspension;
use polyroll_model::{Robot, rollout};
use std::fmt::Write as _;

/// What the replay draws: the frame, the moving mass, its suspension and the ground, and the
/// sampled trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayScene {
    /// Title shown in the page (any text; it is escaped).
    pub title: String,
    /// Frame vertices, body frame about the centroid, m.
    pub vertices: Vec<[f64; 3]>,
    /// Frame edges as pairs of indices into `vertices` (pairs out of range are dropped).
    pub edges: Vec<[usize; 2]>,
    /// Radius of the moving mass, m (`None`: no mass, or drawn with a small default radius if
    /// the samples have mass positions).
    pub mass_radius: Option<f64>,
    /// Spring or string anchor points on the frame, body frame about the centroid, m; each is
    /// drawn as a line to the mass.
    pub anchors: Vec<[f64; 3]>,
    /// The ground's outward normal (world, need not be unit); the ground plane passes through
    /// the world origin. World Z is up.
    pub ground_normal: [f64; 3],
    /// The trajectory, in time order.
    pub samples: Vec<ReplaySample>,
}

/// One sample of the trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplaySample {
    /// Time, s.
    pub t: f64,
    /// Frame centroid (world), m.
    pub position: [f64; 3],
    /// Frame orientation, body to world (w, x, y, z).
    pub orientation: [f64; 4],
    /// Moving-mass centre (world), m; `None` (or non-finite) where there is none.
    pub mass: Option<[f64; 3]>,
    /// The face the frame rests on.
    pub face: usize,
    /// Roll angle so far, rad.
    pub roll_angle_rad: f64,
}

/// The scene of a rollout of `robot` (its trajectory recorded): the frame's vertices and edges,
/// the moving mass and its radius, the anchors (strings: the string anchors; springs: the
/// drive's ellipse centre, drawn as one line to the mass) and the ground.
pub fn scene_from_rollout(
    robot: &Robot,
    trajectory: &[rollout::Sample],
    title: impl Into<String>,
) -> ReplayScene {
    let anchors = match &robot.drive {
        Some(d) => match &d.suspension {
            Suspension::Strings { anchors, .. } => anchors.iter().map(|a| a.to_array()).collect(),
            Suspension::Spring { .. } => vec![d.centre.to_array()],
        },
        None => Vec::new(),
    };
    ReplayScene {
        title: title.into(),
        vertices: robot
            .geometry
            .vertices()
            .iter()
            .map(|v| v.to_array())
            .collect(),
        edges: robot.geometry.polyhedron().edges().to_vec(),
        mass_radius: robot.moving_mass.map(|(_, r)| r),
        anchors,
        ground_normal: robot.ground_normal.to_array(),
        samples: trajectory
            .iter()
            .map(|s| ReplaySample {
                t: s.t,
                position: s.position,
                orientation: s.orientation,
                mass: s.mass.iter().all(|x| x.is_finite()).then_some(s.mass),
                face: s.face,
                roll_angle_rad: s.roll_angle_rad,
            })
            .collect(),
    }
}

/// Significant digits of the embedded numbers: time, lengths, and angles / quaternions.
const SIG_TIME: usize = 7;
const SIG_LENGTH: usize = 6;
const SIG_ANGLE: usize = 5;

/// The replay as one self-contained HTML document.
pub fn replay_html(scene: &ReplayScene) -> String {
    let data = scene_json(scene);
    let title = html_escape(&scene.title);
    let mut out = String::with_capacity(data.len() + TEMPLATE_HEAD.len() + TEMPLATE_SCRIPT.len());
    out.push_str(&TEMPLATE_HEAD.replace("__TITLE__", &title));
    out.push_str("<script type=\"application/json\" id=\"replay-data\">");
    out.push_str(&data);
    out.push_str("</script>\n<script>\n");
    out.push_str(TEMPLATE_SCRIPT);
    out.push_str("</script>\n</body>\n</html>\n");
    out
}

/// The scene as compact, column-wise JSON, safe to embed in a `<script>` element (no `<`, `>`
/// or `&` appear literally).
fn scene_json(scene: &ReplayScene) -> String {
    let n = scene.samples.len();
    let mut s = String::with_capacity(n * 110 + 1024);
    s.push_str("{\"title\":");
    json_string(&mut s, &scene.title);
    s.push_str(",\"v\":");
    let vs: Vec<f64> = scene.vertices.iter().flatten().copied().collect();
    nums(&mut s, &vs, SIG_LENGTH);
    s.push_str(",\"e\":[");
    let mut first = true;
    for e in scene
        .edges
        .iter()
        .filter(|e| e[0] < scene.vertices.len() && e[1] < scene.vertices.len())
    {
        if !first {
            s.push(',');
        }
        first = false;
        let _ = write!(s, "{},{}", e[0], e[1]);
    }
    s.push_str("],\"r\":");
    match scene.mass_radius {
        Some(r) if r.is_finite() && r > 0.0 => num(&mut s, r, SIG_LENGTH),
        _ => s.push_str("null"),
    }
    s.push_str(",\"a\":");
    let an: Vec<f64> = scene.anchors.iter().flatten().copied().collect();
    nums(&mut s, &an, SIG_LENGTH);
    s.push_str(",\"n\":");
    nums(&mut s, &scene.ground_normal, SIG_ANGLE);
    s.push_str(",\"t\":");
    let t: Vec<f64> = scene.samples.iter().map(|x| x.t).collect();
    nums(&mut s, &t, SIG_TIME);
    s.push_str(",\"p\":");
    let p: Vec<f64> = scene.samples.iter().flat_map(|x| x.position).collect();
    nums(&mut s, &p, SIG_LENGTH);
    s.push_str(",\"q\":");
    let q: Vec<f64> = scene.samples.iter().flat_map(|x| x.orientation).collect();
    nums(&mut s, &q, SIG_ANGLE);
    s.push_str(",\"m\":");
    let has_mass = scene
        .samples
        .iter()
        .any(|x| x.mass.is_some_and(|m| m.iter().all(|c| c.is_finite())));
    if has_mass {
        let m: Vec<f64> = scene
            .samples
            .iter()
            .flat_map(|x| x.mass.unwrap_or([f64::NAN; 3]))
            .collect();
        nums(&mut s, &m, SIG_LENGTH);
    } else {
        s.push_str("null");
    }
    s.push_str(",\"f\":[");
    for (i, x) in scene.samples.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(s, "{}", x.face);
    }
    s.push_str("],\"roll\":");
    let r: Vec<f64> = scene.samples.iter().map(|x| x.roll_angle_rad).collect();
    nums(&mut s, &r, SIG_ANGLE);
    s.push('}');
    s
}

/// Appends `xs` as a JSON array of numbers rounded to `sig` significant digits.
fn nums(out: &mut String, xs: &[f64], sig: usize) {
    out.push('[');
    for (i, &x) in xs.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        num(out, x, sig);
    }
    out.push(']');
}

/// Appends `x` rounded to `sig` significant digits, as short as it goes (`null` if not finite).
fn num(out: &mut String, x: f64, sig: usize) {
    if !x.is_finite() {
        out.push_str("null");
        return;
    }
    if x == 0.0 {
        out.push('0');
        return;
    }
    let e = format!("{:.*e}", sig.max(1) - 1, x);
    let v: f64 = e.parse().unwrap_or(x);
    if (1e-4..1e15).contains(&v.abs()) {
        // The shortest representation that reads back as the rounded value.
        let _ = write!(out, "{v}");
    } else {
        let (mantissa, exponent) = e.split_once('e').unwrap_or((&e, "0"));
        let mantissa = if mantissa.contains('.') {
            mantissa.trim_end_matches('0').trim_end_matches('.')
        } else {
            mantissa
        };
        let _ = write!(out, "{mantissa}e{exponent}");
    }
}

/// Appends `text` as a JSON string literal that can sit inside an HTML `<script>` element.
fn json_string(out: &mut String, text: &str) {
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '<' | '>' | '&' | '\u{2028}' | '\u{2029}' => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c if (c as u32) < 0x20 || c as u32 == 0x7f => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

/// `text` escaped for HTML text and attribute values.
fn html_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c if (c as u32) < 0x20 && c != '\n' && c != '\t' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

const TEMPLATE_HEAD: &str = r##"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="polyroll">
<title>__TITLE__ &middot; polyroll replay</title>
<style>
html,body{margin:0;height:100%;overflow:hidden;background:#0f1722;color:#e6edf3;font:13px/1.35 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif}
#view{position:fixed;left:0;top:0;width:100%;height:100%;display:block;cursor:grab;touch-action:none}
#view.drag{cursor:grabbing}
#overlay{position:fixed;left:12px;top:10px;pointer-events:none;text-shadow:0 1px 2px #000}
#overlay h1{font-size:15px;margin:0 0 5px;font-weight:600}
#readout{font:13px ui-monospace,SFMono-Regular,Menlo,Consolas,monospace;background:rgba(15,23,34,.75);padding:4px 8px;border-radius:4px;display:inline-block}
#help{position:fixed;right:12px;top:10px;text-align:right;color:#9aa7b4;font-size:12px;pointer-events:none;text-shadow:0 1px 2px #000}
.key{display:inline-block;width:10px;height:10px;border-radius:2px;margin:0 4px 0 10px;vertical-align:-1px}
#bar{position:fixed;left:0;right:0;bottom:0;display:flex;gap:10px;align-items:center;padding:7px 12px;background:rgba(10,16,24,.88);border-top:1px solid #243244}
#slider{flex:1;min-width:80px}
#clock{font:12px ui-monospace,SFMono-Regular,Menlo,Consolas,monospace;white-space:nowrap;color:#9aa7b4}
button,select{background:#1c2733;color:#e6edf3;border:1px solid #34465a;border-radius:4px;padding:3px 10px;font:inherit}
button:hover,select:hover{border-color:#5b7590}
label{white-space:nowrap}
#nojs{position:fixed;left:12px;top:80px}
</style>
</head>
<body>
<canvas id="view" aria-label="3D replay of the rollout"></canvas>
<div id="overlay"><h1 id="title">__TITLE__</h1><div id="readout">t = <span id="ov-t">0.000</span> s &middot; face <span id="ov-face">0</span> &middot; roll <span id="ov-roll">0.000</span> rad</div></div>
<div id="help">drag: orbit &middot; wheel: zoom &middot; double-click: reset view<br>space: play/pause &middot; &larr;/&rarr;: step<br><span class="key" style="background:#ff9f1c"></span>frame<span class="key" style="background:#e5484d"></span>mass<span class="key" style="background:#7ee787"></span>springs/strings<span class="key" style="background:#5d7188"></span>ground</div>
<div id="bar">
<button id="play" type="button">Play</button>
<input id="slider" type="range" min="0" max="1" step="any" value="0" aria-label="time (s)">
<span id="clock">0.000 / 0.000 s</span>
<label>speed <select id="speed"><option value="0.25">0.25x</option><option value="0.5">0.5x</option><option value="1" selected>1x</option><option value="2">2x</option><option value="4">4x</option></select></label>
<label><input id="follow" type="checkbox" checked> follow</label>
<label><input id="loop" type="checkbox" checked> loop</label>
<button id="reset" type="button">Reset view</button>
</div>
<noscript><p id="nojs">This replay needs JavaScript.</p></noscript>
"##;

const TEMPLATE_SCRIPT: &str = r##"(function () {
"use strict";
var D = JSON.parse(document.getElementById("replay-data").textContent);
var DEG = Math.PI / 180;

function v3(a, i) { return [a[3 * i], a[3 * i + 1], a[3 * i + 2]]; }
function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
function scale(a, s) { return [a[0] * s, a[1] * s, a[2] * s]; }
function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
function len(a) { return Math.sqrt(dot(a, a)); }
function unit(a, fallback) { var l = len(a); return l > 1e-12 && isFinite(l) ? scale(a, 1 / l) : fallback; }
function finite3(a) { return Number.isFinite(a[0]) && Number.isFinite(a[1]) && Number.isFinite(a[2]); }
function lerp3(a, b, f) { return [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f]; }
function rotate(q, v) {
  var w = q[0], u = [q[1], q[2], q[3]];
  var t = scale(cross(u, v), 2);
  return add(add(v, scale(t, w)), cross(u, t));
}
function clamp(x, lo, hi) { return Math.min(hi, Math.max(lo, x)); }

// The scene.
var verts = [], edges = [], anchors = [], i;
for (i = 0; 3 * i + 2 < D.v.length; i++) verts.push(v3(D.v, i));
for (i = 0; i + 1 < D.e.length; i += 2) if (D.e[i] < verts.length && D.e[i + 1] < verts.length) edges.push([D.e[i], D.e[i + 1]]);
for (i = 0; 3 * i + 2 < D.a.length; i++) anchors.push(v3(D.a, i));
var normal = unit(D.n, [0, 0, 1]);
var T = D.t, P = D.p, Q = D.q, M = D.m, F = D.f, R = D.roll;
if (!T.length) { T = [0]; P = [0, 0, 0]; Q = [1, 0, 0, 0]; M = null; F = [0]; R = [0]; }
var S = T.length, t0 = T[0], t1 = T[S - 1];
var size = 0;
verts.concat(anchors).forEach(function (v) { size = Math.max(size, len(v)); });
if (!(size > 0)) size = 0.5;
var massRadius = Number.isFinite(D.r) && D.r > 0 ? D.r : 0.06 * size;
// Ground basis: e1 along world x projected on the plane, e2 = n x e1.
var e1 = sub([1, 0, 0], scale(normal, normal[0]));
if (len(e1) < 1e-6) e1 = sub([0, 1, 0], scale(normal, normal[1]));
e1 = unit(e1, [1, 0, 0]);
var e2 = cross(normal, e1);
var spacing = (function () {
  var x = size * 0.6, p = Math.pow(10, Math.floor(Math.log10(x))), m = x / p;
  return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
})();
function onGround(p) { return sub(p, scale(normal, dot(p, normal))); }
// Overview target and distance (follow off): the whole trajectory.
var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
for (i = 0; i < S; i++) { var pp = v3(P, i); for (var k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], pp[k]); hi[k] = Math.max(hi[k], pp[k]); } }
var overviewTarget = scale(add(lo, hi), 0.5), overviewDist = Math.max(4.2 * size, 1.3 * len(sub(hi, lo)));

// The pose at a time: interpolated between samples (face: the nearest sample).
function locate(time) {
  if (!(time > t0)) return [0, 0];
  if (time >= t1) return [S - 1, 0];
  var a = 0, b = S - 1;
  while (b - a > 1) { var mid = (a + b) >> 1; if (T[mid] <= time) a = mid; else b = mid; }
  var dt = T[b] - T[a];
  return [a, dt > 0 ? (time - T[a]) / dt : 0];
}
function pose(time) {
  var l = locate(time), a = l[0], f = l[1], b = Math.min(a + 1, S - 1);
  var qa = [Q[4 * a], Q[4 * a + 1], Q[4 * a + 2], Q[4 * a + 3]];
  var qb = [Q[4 * b], Q[4 * b + 1], Q[4 * b + 2], Q[4 * b + 3]];
  var s = qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3] < 0 ? -1 : 1;
  var q = [0, 1, 2, 3].map(function (j) { return qa[j] + (s * qb[j] - qa[j]) * f; });
  var ql = Math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  q = ql > 0 ? q.map(function (x) { return x / ql; }) : [1, 0, 0, 0];
  var mass = null;
  if (M) {
    var ma = v3(M, a), mb = v3(M, b);
    if (finite3(ma) && finite3(mb)) mass = lerp3(ma, mb, f);
    else if (finite3(f < 0.5 ? ma : mb)) mass = f < 0.5 ? ma : mb;
  }
  var near = f < 0.5 ? a : b;
  return { pos: lerp3(v3(P, a), v3(P, b), f), q: q, mass: mass, face: F[near], roll: R[a] + (R[b] - R[a]) * f, index: near };
}

// Page elements and state.
var canvas = document.getElementById("view"), ctx = canvas.getContext("2d");
var slider = document.getElementById("slider"), playBtn = document.getElementById("play");
var speedSel = document.getElementById("speed"), followBox = document.getElementById("follow");
var loopBox = document.getElementById("loop"), clock = document.getElementById("clock");
var ovT = document.getElementById("ov-t"), ovFace = document.getElementById("ov-face"), ovRoll = document.getElementById("ov-roll");
document.getElementById("title").textContent = D.title;
slider.min = String(t0); slider.max = String(t1);
slider.setAttribute("aria-valuemin", t0.toFixed(3));
slider.setAttribute("aria-valuemax", t1.toFixed(3));
var time = t0, playing = false, speed = 1, dirty = true, last = null;
var cam = { az: 0, el: 0, dist: 1, target: [0, 0, 0] };
function resetView() {
  cam.az = -62 * DEG; cam.el = 20 * DEG;
  cam.dist = followBox.checked ? 4.2 * size : overviewDist;
  cam.target = followBox.checked ? pose(time).pos : overviewTarget;
  dirty = true;
}
function setTime(x) {
  time = clamp(Number.isFinite(x) ? x : t0, t0, t1);
  dirty = true;
}
function setPlaying(p) {
  playing = p;
  playBtn.textContent = p ? "Pause" : "Play";
  last = null;
}

// Drawing.
var W = 0, H = 0, dpr = 1, eye, fwd, right, up, focal, nearZ;
function resize() {
  dpr = window.devicePixelRatio || 1;
  W = Math.max(1, window.innerWidth); H = Math.max(1, window.innerHeight);
  canvas.width = Math.round(W * dpr); canvas.height = Math.round(H * dpr);
  dirty = true;
}
function setCamera() {
  var ce = Math.cos(cam.el), dir = [ce * Math.cos(cam.az), ce * Math.sin(cam.az), Math.sin(cam.el)];
  eye = add(cam.target, scale(dir, cam.dist));
  fwd = scale(dir, -1);
  right = unit(cross(fwd, [0, 0, 1]), [1, 0, 0]);
  up = cross(right, fwd);
  focal = 0.5 * H / Math.tan(22.5 * DEG);
  nearZ = 0.02 * size;
}
function toCam(p) { var d = sub(p, eye); return [dot(d, right), dot(d, up), dot(d, fwd)]; }
function screen(c) { return [W / 2 + focal * c[0] / c[2], H / 2 - focal * c[1] / c[2]]; }
// Adds the segment a-b (camera space) to the current path, clipped to the near plane.
function segment(a, b) {
  if (a[2] < nearZ && b[2] < nearZ) return;
  if (a[2] < nearZ) a = lerp3(a, b, (nearZ - a[2]) / (b[2] - a[2]));
  else if (b[2] < nearZ) b = lerp3(b, a, (nearZ - b[2]) / (a[2] - b[2]));
  var sa = screen(a), sb = screen(b);
  ctx.moveTo(sa[0], sa[1]); ctx.lineTo(sb[0], sb[1]);
}
function drawGround() {
  var K = 14, buckets = [], b;
  for (b = 0; b < 6; b++) buckets.push([]);
  var c = onGround(cam.target), cu = Math.round(dot(c, e1) / spacing), cv = Math.round(dot(c, e2) / spacing);
  function pt(u, v) { return toCam(add(scale(e1, u * spacing), scale(e2, v * spacing))); }
  function put(u0, v0, u1, v1) {
    var du = (u0 + u1) / 2 - cu, dv = (v0 + v1) / 2 - cv, r = Math.sqrt(du * du + dv * dv) / K;
    if (r >= 1) return;
    buckets[Math.min(5, Math.floor(r * 6))].push([pt(u0, v0), pt(u1, v1)]);
  }
  for (var j = -K; j <= K; j++) for (var s = -K; s < K; s++) {
    put(cu + j, cv + s, cu + j, cv + s + 1);
    put(cu + s, cv + j, cu + s + 1, cv + j);
  }
  ctx.lineWidth = 1;
  for (b = 0; b < 6; b++) {
    ctx.strokeStyle = "rgba(93,113,136," + (0.75 * (1 - b / 6)).toFixed(3) + ")";
    ctx.beginPath();
    buckets[b].forEach(function (sg) { segment(sg[0], sg[1]); });
    ctx.stroke();
  }
}
function drawTrail(index) {
  if (index < 1) return;
  var step = Math.max(1, Math.ceil(index / 1500)), prev = toCam(onGround(v3(P, 0)));
  ctx.strokeStyle = "rgba(255,159,28,0.35)"; ctx.lineWidth = 2;
  ctx.beginPath();
  for (var j = step; j <= index; j += step) {
    var c = toCam(onGround(v3(P, Math.min(j, index))));
    segment(prev, c); prev = c;
  }
  ctx.stroke();
}
function render() {
  dirty = false;
  var p = pose(time);
  if (followBox.checked) cam.target = p.pos;
  setCamera();
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  var g = ctx.createLinearGradient(0, 0, 0, H);
  g.addColorStop(0, "#17222f"); g.addColorStop(1, "#0b1119");
  ctx.fillStyle = g; ctx.fillRect(0, 0, W, H);
  ctx.lineCap = "round"; ctx.lineJoin = "round";
  drawGround();
  drawTrail(p.index);
  var world = verts.map(function (v) { return add(p.pos, rotate(p.q, v)); });
  var cv = world.map(toCam);
  // Shadow of the frame on the ground.
  ctx.strokeStyle = "rgba(0,0,0,0.45)"; ctx.lineWidth = 3;
  ctx.beginPath();
  edges.forEach(function (e) { segment(toCam(onGround(world[e[0]])), toCam(onGround(world[e[1]]))); });
  ctx.stroke();
  // Frame edges, farther first, dimmed with depth; the mass in between.
  var zs = cv.map(function (c) { return c[2]; });
  var zmin = Math.min.apply(null, zs.concat([Infinity])), zmax = Math.max.apply(null, zs.concat([-Infinity]));
  var order = edges.map(function (e) { return [e, (cv[e[0]][2] + cv[e[1]][2]) / 2]; });
  order.sort(function (x, y) { return y[1] - x[1]; });
  var mc = p.mass ? toCam(p.mass) : null, mz = mc ? mc[2] : -Infinity, drawn = false;
  function drawMass() {
    drawn = true;
    if (!p.mass) return;
    ctx.strokeStyle = "#7ee787"; ctx.lineWidth = 1.5;
    ctx.beginPath();
    anchors.forEach(function (a) { segment(toCam(add(p.pos, rotate(p.q, a))), mc); });
    ctx.stroke();
    ctx.fillStyle = "#7ee787";
    anchors.forEach(function (a) {
      var c = toCam(add(p.pos, rotate(p.q, a)));
      if (c[2] > nearZ) { var s = screen(c); ctx.beginPath(); ctx.arc(s[0], s[1], 2.5, 0, 2 * Math.PI); ctx.fill(); }
    });
    if (mc[2] > nearZ) {
      var s = screen(mc), r = Math.max(2, focal * massRadius / mc[2]);
      var grad = ctx.createRadialGradient(s[0] - 0.35 * r, s[1] - 0.35 * r, 0.1 * r, s[0], s[1], r);
      grad.addColorStop(0, "#ffb3b5"); grad.addColorStop(0.45, "#e5484d"); grad.addColorStop(1, "#7a1820");
      ctx.fillStyle = grad;
      ctx.beginPath(); ctx.arc(s[0], s[1], r, 0, 2 * Math.PI); ctx.fill();
    }
  }
  order.forEach(function (o) {
    if (!drawn && o[1] < mz) drawMass();
    ctx.lineWidth = 3;
    var depth = zmax > zmin ? (o[1] - zmin) / (zmax - zmin) : 0;
    ctx.strokeStyle = "rgba(255,159,28," + (1 - 0.4 * depth).toFixed(3) + ")";
    ctx.beginPath(); segment(cv[o[0][0]], cv[o[0][1]]); ctx.stroke();
  });
  if (!drawn) drawMass();
  // Readout.
  ovT.textContent = time.toFixed(3);
  ovFace.textContent = String(p.face);
  ovRoll.textContent = p.roll.toFixed(3);
  clock.textContent = time.toFixed(3) + " / " + t1.toFixed(3) + " s";
  if (document.activeElement !== slider || playing) slider.value = String(time);
  slider.setAttribute("aria-valuenow", Number(slider.value).toFixed(3));
  slider.setAttribute("aria-valuetext", time.toFixed(3) + " s");
}

// The URL hash: t (s), play, speed, follow, az, el (deg), zoom.
function applyHash() {
  var h = {}, had = false;
  location.hash.replace(/^#/, "").split("&").forEach(function (kv) {
    var j = kv.indexOf("="), k = j < 0 ? kv : kv.slice(0, j);
    if (k) h[decodeURIComponent(k)] = j < 0 ? "" : decodeURIComponent(kv.slice(j + 1));
  });
  if ("follow" in h) followBox.checked = h.follow !== "0";
  if ("loop" in h) loopBox.checked = h.loop !== "0";
  if ("speed" in h) {
    var want = parseFloat(h.speed), best = speedSel.options[0];
    for (var j = 0; j < speedSel.options.length; j++) {
      var o = speedSel.options[j];
      if (Math.abs(Math.log(o.value / want)) < Math.abs(Math.log(best.value / want))) best = o;
    }
    if (want > 0) { speedSel.value = best.value; speed = Number(best.value); }
  }
  if ("t" in h) { setTime(parseFloat(h.t)); had = true; }
  resetView();
  if ("az" in h && isFinite(parseFloat(h.az))) cam.az = parseFloat(h.az) * DEG;
  if ("el" in h && isFinite(parseFloat(h.el))) cam.el = clamp(parseFloat(h.el), 2, 89) * DEG;
  if ("zoom" in h && parseFloat(h.zoom) > 0) cam.dist /= parseFloat(h.zoom);
  setPlaying(had ? h.play === "1" : true);
}

// Controls.
playBtn.addEventListener("click", function () {
  if (!playing && time >= t1) setTime(t0);
  setPlaying(!playing);
});
slider.addEventListener("input", function () { setTime(Number(slider.value)); });
speedSel.addEventListener("change", function () { speed = Number(speedSel.value); });
followBox.addEventListener("change", function () { if (!followBox.checked) cam.target = pose(time).pos; dirty = true; });
document.getElementById("reset").addEventListener("click", resetView);
canvas.addEventListener("dblclick", resetView);
var drag = null;
canvas.addEventListener("pointerdown", function (e) {
  drag = { x: e.clientX, y: e.clientY }; canvas.classList.add("drag");
  if (canvas.setPointerCapture) canvas.setPointerCapture(e.pointerId);
});
canvas.addEventListener("pointermove", function (e) {
  if (!drag) return;
  cam.az -= (e.clientX - drag.x) * 0.01;
  cam.el = clamp(cam.el + (e.clientY - drag.y) * 0.01, 2 * DEG, 89 * DEG);
  drag = { x: e.clientX, y: e.clientY }; dirty = true;
});
function endDrag() { drag = null; canvas.classList.remove("drag"); }
canvas.addEventListener("pointerup", endDrag);
canvas.addEventListener("pointercancel", endDrag);
canvas.addEventListener("wheel", function (e) {
  e.preventDefault();
  cam.dist = clamp(cam.dist * Math.exp(e.deltaY * 0.0015), 0.3 * size, 500 * size);
  dirty = true;
}, { passive: false });
window.addEventListener("keydown", function (e) {
  var tag = e.target && e.target.tagName;
  if (tag === "BUTTON" || tag === "SELECT" || (tag === "INPUT" && e.target.type !== "checkbox")) return;
  var l = locate(time);
  if (e.key === " ") { e.preventDefault(); playBtn.click(); }
  else if (e.key === "ArrowRight") { setPlaying(false); setTime(T[Math.min(S - 1, l[0] + 1)]); }
  else if (e.key === "ArrowLeft") { setPlaying(false); setTime(T[l[1] > 0 ? l[0] : Math.max(0, l[0] - 1)]); }
  else if (e.key === "Home") setTime(t0);
  else if (e.key === "End") setTime(t1);
});
window.addEventListener("resize", resize);
window.addEventListener("hashchange", function () { applyHash(); });

function tick(now) {
  if (playing) {
    if (last !== null) {
      time += (now - last) / 1000 * speed;
      if (time >= t1) {
        if (loopBox.checked && t1 > t0) time = t0;
        else { time = t1; setPlaying(false); }
      }
      dirty = true;
    }
    last = now;
  }
  if (dirty) render();
  window.requestAnimationFrame(tick);
}
resize();
applyHash();
render();
document.body.setAttribute("data-ready", "1");
window.requestAnimationFrame(tick);
})();
"##;

#[cfg(test)]
mod tests {
    use super::*;

    fn fmt(x: f64, sig: usize) -> String {
        let mut s = String::new();
        num(&mut s, x, sig);
        s
    }

    #[test]
    fn numbers_are_short_and_rounded() {
        assert_eq!(fmt(0.0, 5), "0");
        assert_eq!(fmt(-0.0, 5), "0");
        assert_eq!(fmt(1.0, 5), "1");
        assert_eq!(fmt(29.99, 7), "29.99");
        assert_eq!(fmt(std::f64::consts::PI, 5), "3.1416");
        assert_eq!(fmt(-0.000123456789, 5), "-0.00012346");
        assert_eq!(fmt(1.23456789e-9, 5), "1.2346e-9");
        assert_eq!(fmt(1e-17, 5), "1e-17");
        assert_eq!(fmt(123456.789, 5), "123460");
        assert_eq!(fmt(f64::NAN, 5), "null");
        assert_eq!(fmt(f64::INFINITY, 5), "null");
    }

    #[test]
    fn title_is_escaped() {
        let scene = ReplayScene {
            title: "a <b> & \"c\" </script><!-- 'd'\u{2028}".into(),
            vertices: vec![[0.0; 3]],
            edges: vec![[0, 0], [0, 7]],
            mass_radius: None,
            anchors: vec![],
            ground_normal: [0.0, 0.0, 1.0],
            samples: vec![],
        };
        let html = replay_html(&scene);
        assert_eq!(html.matches("</script>").count(), 2);
        assert!(!html.contains("<b>") && !html.contains("<!--"));
        assert!(
            html.contains("a &lt;b&gt; &amp; &quot;c&quot; &lt;/script&gt;&lt;!-- &#39;d&#39;")
        );
        assert!(html.contains(r#""title":"a \u003cb\u003e \u0026 \"c\" \u003c/script\u003e"#));
        assert!(html.contains(r#""e":[0,0]"#), "out-of-range edge dropped");
        assert!(!html.contains("http://") && !html.contains("https://"));
    }

    #[test]
    fn a_preset_rollout_becomes_a_scene() {
        for (preset, strings) in [("octagon-rolling", false), ("prototype-icosahedron", true)] {
            let config =
                polyroll_model::presets::preset(preset, &["sim.duration=0.5".into()]).unwrap();
            let robot = Robot::build(&config).unwrap();
            let run = rollout::run(&robot, true).unwrap();
            let scene = scene_from_rollout(&robot, &run.trajectory, preset);
            assert_eq!(scene.samples.len(), run.trajectory.len());
            assert!(!scene.samples.is_empty(), "{preset}");
            assert_eq!(scene.vertices.len(), robot.geometry.vertices().len());
            assert!(scene.edges.len() >= scene.vertices.len(), "{preset}");
            assert!(scene.mass_radius.is_some() && scene.samples[0].mass.is_some());
            assert_eq!(scene.anchors.len() > 1, strings, "{preset}");
            let html = replay_html(&scene);
            assert!(html.contains(&format!("<h1 id=\"title\">{preset}</h1>")));
        }
    }

    #[test]
    fn thirty_seconds_at_100_hz_stay_small() {
        let samples = (0..3000)
            .map(|i| {
                let t = i as f64 * 0.01;
                let (s, c) = (0.7 * t).sin_cos();
                ReplaySample {
                    t,
                    position: [0.123456789 * t, 0.001 * s, 0.1 + 0.01 * c],
                    orientation: [c, 0.01 * s, s, 1e-3 * c],
                    mass: Some([0.123456789 * t + 0.02 * c, 0.003 * s, 0.1 + 0.02 * s]),
                    face: (t as usize) % 8,
                    roll_angle_rad: 0.7 * t,
                }
            })
            .collect();
        let scene = ReplayScene {
            title: "size".into(),
            vertices: vec![[0.1; 3]; 16],
            edges: vec![[0, 1]; 24],
            mass_radius: Some(0.02),
            anchors: vec![[0.1; 3]; 4],
            ground_normal: [0.0, 0.0, 1.0],
            samples,
        };
        let html = replay_html(&scene);
        assert!(html.len() < 400_000, "{} bytes", html.len());
    }
}
