#include "dqlcs/app/figures/replay.hpp"

#include "dqlcs/app/figures/room.hpp"
#include "dqlcs/app/output/json.hpp"
#include "dqlcs/app/output/text.hpp"
#include "dqlcs/core/classifier.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <utility>

namespace dqlcs::app {

void TrialTrace::end_trial(std::uint32_t trial) {
  if (trial == trial_) kept_ = std::move(running_);
  running_.clear();
}

namespace {

/// The host's phases, which tile its time (trace.hpp), as the time bar colours them.
struct PhaseStyle {
  devices::Phase phase;
  const char* name;
  const char* color;
};
constexpr PhaseStyle kHostPhases[] = {
    {devices::Phase::sense, "sense", "#1f77b4"},
    {devices::Phase::compute, "compute", "#ff7f0e"},
    {devices::Phase::command, "command", "#2ca02c"},
    {devices::Phase::kill, "kill", "#d62728"},
    {devices::Phase::recover, "recover", "#8c564b"},
    {devices::Phase::hold, "hold", "#bbbbbb"},
    {devices::Phase::stall_extension, "stall extension", "#9467bd"},
};

/// The page's data: a frame each decision (where the robot was when its sensors were read, what
/// each sonar heard, the condition and action), the end, and the host's phases.
Json replay_data(const dsl::ScenarioModel& m, const TrialRecord& t, const std::vector<devices::TraceEvent>& events,
                 const PathPoint& last) {
  const auto& groups = m.world.robot.groups;
  Json frames = Json::array();
  Json echoes = Json::array();
  Json pose; // at the cycle's first ping
  for (const auto& e : events) {
    using devices::Phase;
    if (e.phase == Phase::time_of_flight) {
      if (e.index == 0) {
        echoes = Json::array();
        pose = {{"t", e.start.seconds()},
                {"x", e.x_m},
                {"y", e.y_m},
                {"heading_deg", devices::to_deg(e.heading_rad) + 0.0}};
      }
      echoes.push_back({{"group", e.index < groups.size() ? groups[e.index].name : std::to_string(e.index)},
                        {"echo_m", json_number(e.echo_m)}});
    } else if (e.phase == Phase::decide && !pose.is_null()) {
      const auto bits = m.arch.condition_bits(e.module);
      Json f = pose;
      f["cycle"] = frames.size() + 1;
      f["decided_s"] = e.start.seconds();
      f["module"] = m.arch.modules[e.module].name;
      f["condition"] = bit_string(e.state, bits);
      f["reads"] = m.condition_reading(e.module, e.state);
      f["action"] = bit_string(e.action_bits, m.arch.modules[e.module].output_bits);
      f["does"] = m.action_reading(e.module, e.action_bits);
      f["stall_counter"] = e.stall_counter;
      f["sonar"] = echoes;
      frames.push_back(std::move(f));
    }
  }
  Json phases = Json::array();
  for (const auto& e : events)
    for (const auto& p : kHostPhases)
      if (e.phase == p.phase && e.end > e.start)
        phases.push_back({{"phase", p.name}, {"from", e.start.seconds()}, {"to", e.end.seconds()}});
  Json end = {{"t", t.result.duration.seconds()},
              {"x", last.x_m},
              {"y", last.y_m},
              {"heading_deg", devices::to_deg(last.heading_rad) + 0.0},
              {"outcome", std::string(to_string(t.result.outcome))},
              {"cycles", t.result.cycles},
              {"estop", last.estop_cause}};
  return {{"trial", t.trial}, {"frames", frames}, {"end", end}, {"phases", phases}};
}

} // namespace

std::string replay_html(const dsl::ScenarioModel& m, const TrialRecord& t,
                        const std::vector<devices::TraceEvent>& events, const PathPoint& end,
                        const std::string& source) {
  const RoomView v = room_view(m);
  const double height = v.bottom() + 30.0;
  std::string room = svg_open(v, height, "");
  room += room_svg(m, v, StartLabels::none);
  const double r_px = m.world.robot.radius_m * v.s;
  // The robot, drawn at the origin and moved by the script; its path so far as a polyline.
  room += fmt::format("<polyline id=\"trail\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"2\" points=\"\"/>\n"
                      "<g id=\"robot\"><circle r=\"{:.1f}\" fill=\"#1f77b4\" fill-opacity=\"0.25\" stroke=\"#1f77b4\" "
                      "stroke-width=\"2\"/><line x1=\"0\" y1=\"0\" x2=\"{:.1f}\" y2=\"0\" stroke=\"#1f77b4\" "
                      "stroke-width=\"3\"/></g>\n</svg>\n",
                      r_px, r_px + 10);
  std::string data = json_text(replay_data(m, t, events, end), 0);
  // Inside <script>, "</" would end the element: JSON allows "<\/" for it.
  for (std::size_t at = data.find("</"); at != std::string::npos; at = data.find("</", at + 3))
    data.insert(at + 1, "\\");
  std::string legend;
  for (const auto& p : kHostPhases)
    legend += fmt::format("<span><i style=\"background:{}\"></i>{}</span>", p.color, p.name);
  std::string colors = "{";
  for (const auto& p : kHostPhases)
    colors += fmt::format("{}\"{}\": \"{}\"", colors.size() > 1 ? ", " : "", p.name, p.color);
  colors += "}";
  const std::string title = fmt::format("{}: trial {} replayed", m.name, t.trial);
  return fmt::format(
      R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'">
<title>{0}</title>
<style>
body {{ font-family: sans-serif; margin: 16px; color: #222; }}
#top {{ display: flex; gap: 20px; align-items: flex-start; flex-wrap: wrap; }}
#panel {{ min-width: 300px; font-size: 14px; }}
#panel td {{ padding: 1px 8px 1px 0; vertical-align: top; }}
#panel td:first-child {{ color: #666; }}
code {{ font-size: 14px; }}
#controls {{ margin: 10px 0; display: flex; gap: 8px; align-items: center; }}
#scrub {{ width: 520px; }}
#bar {{ display: block; margin-top: 6px; cursor: pointer; }}
#legend span {{ margin-right: 12px; font-size: 12px; }}
#legend i {{ display: inline-block; width: 10px; height: 10px; margin-right: 4px; }}
</style></head>
<body>
<h1 style="font-size:18px">{0}</h1>
<p>From {1}: the robot's true pose each time its sensors were read (the host never sees it), the condition it
decoded and the action it chose, and the execution cycle's phases on the host's side. {2} cycles, outcome {3}.</p>
<div id="controls">
<button id="play">play</button><button id="prev">&#8592; cycle</button><button id="next">cycle &#8594;</button>
<input id="scrub" type="range" min="0" max="1000" value="0" step="1">
<select id="speed"><option value="1">1&#215;</option><option value="4" selected>4&#215;</option><option value="16">16&#215;</option></select>
<span id="clock"></span>
</div>
<div id="top">
<div id="room">{4}</div>
<div id="panel"><table>
<tr><td>cycle</td><td id="cycle"></td></tr>
<tr><td>time</td><td id="time"></td></tr>
<tr><td>pose</td><td id="pose"></td></tr>
<tr><td>sonar heard</td><td id="sonar"></td></tr>
<tr><td>condition</td><td id="condition"></td></tr>
<tr><td>action</td><td id="action"></td></tr>
<tr><td>stall counter</td><td id="stall"></td></tr>
<tr><td>phase</td><td id="phase"></td></tr>
</table></div>
</div>
<svg id="bar" width="900" height="46"></svg>
<div id="legend">{5}</div>
<script id="data" type="application/json">{6}</script>
<script>
'use strict';
const D = JSON.parse(document.getElementById('data').textContent);
const COLORS = {7};
const V = {{x0: {8}, y1: {9}, s: {10}, left: {11}, top: {12}}};
const X = x => V.left + (x - V.x0) * V.s, Y = y => V.top + (V.y1 - y) * V.s;
const F = D.frames, END = D.end, T = END.t > 0 ? END.t : 1;
const poses = F.concat([END]);
let now = 0, playing = false, last = null;
const $ = id => document.getElementById(id);
const text = (id, s) => {{ $(id).textContent = s; }};
// The time bar: every host phase of the trial, and a cursor.
const NS = 'http://www.w3.org/2000/svg', bar = $('bar'), W = 900;
for (const p of D.phases) {{
  const r = document.createElementNS(NS, 'rect');
  r.setAttribute('x', (p.from / T * W).toFixed(2)); r.setAttribute('y', 4);
  r.setAttribute('width', Math.max(0.5, (p.to - p.from) / T * W).toFixed(2)); r.setAttribute('height', 24);
  r.setAttribute('fill', COLORS[p.phase]);
  const tt = document.createElementNS(NS, 'title'); tt.textContent = p.phase + ' ' + p.from.toFixed(3) + '-' + p.to.toFixed(3) + ' s';
  r.appendChild(tt); bar.appendChild(r);
}}
const cursor = document.createElementNS(NS, 'line');
cursor.setAttribute('y1', 0); cursor.setAttribute('y2', 32); cursor.setAttribute('stroke', '#000'); cursor.setAttribute('stroke-width', 2);
bar.appendChild(cursor);
const axis = document.createElementNS(NS, 'text');
axis.setAttribute('x', 0); axis.setAttribute('y', 44); axis.setAttribute('font-size', 11);
axis.textContent = '0 s, the trial\'s start; the bar spans ' + T.toFixed(1) + ' s of simulated time';
bar.appendChild(axis);
// The frame at time t: the last decision's whose sensors were read by then (-1: none yet).
function frameAt(t) {{ let k = -1; for (let i = 0; i < F.length; ++i) if (F[i].t <= t) k = i; return k; }}
function poseAt(t) {{
  let i = 0; while (i + 1 < poses.length && poses[i + 1].t <= t) ++i;
  const a = poses[i], b = poses[Math.min(i + 1, poses.length - 1)];
  const u = b.t > a.t ? Math.min(1, Math.max(0, (t - a.t) / (b.t - a.t))) : 0;
  let dh = b.heading_deg - a.heading_deg; while (dh > 180) dh -= 360; while (dh < -180) dh += 360;
  return {{x: a.x + u * (b.x - a.x), y: a.y + u * (b.y - a.y), h: a.heading_deg + u * dh}};
}}
function phaseAt(t) {{ for (const p of D.phases) if (p.from <= t && t < p.to) return p.phase; return t >= T ? 'ended' : ''; }}
function show(t) {{
  now = Math.max(0, Math.min(T, t));
  const p = poseAt(now), k = frameAt(now);
  $('robot').setAttribute('transform', 'translate(' + X(p.x).toFixed(1) + ',' + Y(p.y).toFixed(1) + ') rotate(' + (-p.h).toFixed(1) + ')');
  const pts = []; for (const q of poses) if (q.t <= now) pts.push(X(q.x).toFixed(1) + ',' + Y(q.y).toFixed(1));
  pts.push(X(p.x).toFixed(1) + ',' + Y(p.y).toFixed(1));
  $('trail').setAttribute('points', pts.join(' '));
  cursor.setAttribute('x1', (now / T * W).toFixed(1)); cursor.setAttribute('x2', (now / T * W).toFixed(1));
  text('time', now.toFixed(3) + ' s of ' + T.toFixed(3) + ' s');
  text('pose', '(' + p.x.toFixed(2) + ', ' + p.y.toFixed(2) + ') m, ' + p.h.toFixed(0) + '\u00b0');
  text('phase', phaseAt(now));
  if (now >= T) text('cycle', 'ended: ' + END.outcome + (END.estop ? ' (' + END.estop + ')' : '') + ' after ' + END.cycles + ' cycles');
  else text('cycle', k < 0 ? 'before the first decision' : (F[k].cycle + ' of ' + F.length + ' (module ' + F[k].module + ')'));
  if (k >= 0) {{
    text('sonar', F[k].sonar.map(e => e.group + ' ' + (e.echo_m === null ? 'no echo' : e.echo_m.toFixed(2) + ' m')).join(', '));
    text('condition', F[k].condition + ': ' + F[k].reads);
    text('action', F[k].action + ': ' + F[k].does);
    text('stall', String(F[k].stall_counter));
  }}
  $('scrub').value = Math.round(now / T * 1000);
  text('clock', '');
}}
// A timer, not animation frames: a page in the background (or a headless browser's virtual
// time) still plays.
function tick() {{
  if (!playing) return;
  const ts = performance.now();
  if (last !== null) show(now + (ts - last) / 1000 * Number($('speed').value));
  last = ts;
  if (now >= T) {{ playing = false; text('play', 'play'); return; }}
  setTimeout(tick, 40);
}}
function play(on) {{ playing = on; last = null; text('play', on ? 'pause' : 'play'); if (on) {{ if (now >= T) show(0); tick(); }} }}
$('play').onclick = () => play(!playing);
$('next').onclick = () => {{ play(false); const k = frameAt(now); show(k + 1 < F.length ? F[k + 1].t : T); }};
$('prev').onclick = () => {{ play(false); const k = frameAt(now - 1e-9); show(k > 0 ? F[k - 1].t : 0); }};
$('scrub').oninput = e => {{ play(false); show(e.target.value / 1000 * T); }};
bar.onclick = e => {{ play(false); const r = bar.getBoundingClientRect(); show((e.clientX - r.left) / r.width * T); }};
document.addEventListener('keydown', e => {{
  if (e.key === ' ') {{ e.preventDefault(); play(!playing); }}
  if (e.key === 'ArrowRight') $('next').onclick();
  if (e.key === 'ArrowLeft') $('prev').onclick();
}});
// "#cycle=K" opens the page at cycle K, "#end" at the trial's end, "#play" playing.
const hash = location.hash.slice(1);
if (hash.startsWith('cycle=')) {{ const k = Number(hash.slice(6)) - 1; show(k >= 0 && k < F.length ? F[k].t : 0); }}
else if (hash === 'end') show(T);
else show(F.length > 0 ? F[0].t : 0);
if (hash === 'play') play(true);
</script>
</body></html>
)",
      xml_escape(title), xml_escape(source), t.result.cycles, to_string(t.result.outcome), room, legend, data, colors,
      v.x0, v.y1, v.s, v.left, v.top);
}

} // namespace dqlcs::app
