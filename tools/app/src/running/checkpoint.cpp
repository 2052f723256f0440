#include "dqlcs/app/running/checkpoint.hpp"

#include "dqlcs/app/output/records.hpp"
#include "dqlcs/app/output/sha256.hpp"

#include <fmt/format.h>

#include <array>
#include <bit>
#include <charconv>
#include <stdexcept>

namespace dqlcs::app {
namespace {

using records::Damaged;
using records::Reader;
using records::Writer;

constexpr std::string_view kMagic = "dqlcs-checkpoint 2";

/// The counters in the order a checkpoint writes them.
constexpr std::array<std::uint64_t devices::LinkCounters::*, 13> kCounterFields = {
    &devices::LinkCounters::modem_chars_up,
    &devices::LinkCounters::modem_chars_down,
    &devices::LinkCounters::chars_delivered,
    &devices::LinkCounters::chars_lost,
    &devices::LinkCounters::chars_corrupted,
    &devices::LinkCounters::chars_retransmitted,
    &devices::LinkCounters::cycles_abandoned,
    &devices::LinkCounters::packets_mismatched,
    &devices::LinkCounters::base_commands,
    &devices::LinkCounters::base_errors,
    &devices::LinkCounters::sonar_pings,
    &devices::LinkCounters::cycles,
    &devices::LinkCounters::events};

void write_args(Writer& w, const RunArgs& a) {
  w.key("scenario").str(a.scenario);
  w.key("seed").u64(a.seed ? 1 : 0).u64(a.seed.value_or(0));
  w.key("trials").u64(a.trials ? 1 : 0).u64(a.trials.value_or(0));
  w.key("out").str(a.out);
  w.key("outputs").u64(a.trajectory).u64(a.path).str(a.path_trials).u64(a.expert);
  w.key("save_rules").str(a.save_rules);
  w.key("load_rules").str(a.load_rules);
  w.key("sets").u64(a.sets.size());
  for (const auto& s : a.sets) w.str(s);
  w.key("checkpoint_every").u64(a.checkpoint_every);
  w.key("command").str(a.command);
}

RunArgs read_args(Reader& r) {
  RunArgs a;
  r.key("scenario");
  a.scenario = r.str();
  r.key("seed");
  if (r.flag())
    a.seed = r.u64();
  else
    r.u64();
  r.key("trials");
  if (r.flag())
    a.trials = r.u32();
  else
    r.u32();
  r.key("out");
  a.out = r.str();
  r.key("outputs");
  a.trajectory = r.flag();
  a.path = r.flag();
  a.path_trials = r.str();
  a.expert = r.flag();
  r.key("save_rules");
  a.save_rules = r.str();
  r.key("load_rules");
  a.load_rules = r.str();
  r.key("sets");
  for (std::uint32_t n = r.u32(); n-- > 0;) a.sets.push_back(r.str());
  r.key("checkpoint_every");
  a.checkpoint_every = r.u32();
  r.key("command");
  a.command = r.str();
  return a;
}

void write_state(Writer& w, const RunState& s) {
  w.key("done").u64(s.done);
  w.key("streams").u64(s.streams.size());
  for (const auto& [name, st] : s.streams) {
    w.key("stream").str(name);
    for (const auto word : st.words) w.u64(word);
    w.f64(st.spare).u64(st.has_spare);
  }
  w.key("rules").str(s.rules);
  w.key("counters");
  for (const auto field : kCounterFields) w.u64(s.counters.*field);
  w.key("files").u64(s.files.size());
  for (const auto& f : s.files) w.key("file").str(f.name).u64(f.bytes).str(f.sha256);
  w.key("drawn").u64(s.drawn.size());
  for (const auto& p : s.drawn) {
    w.key("point").u64(p.trial).u64(p.cycle).i64(p.time.ns()).f64(p.x_m).f64(p.y_m).f64(p.heading_rad);
    w.str(p.condition).str(p.action).str(p.outcome).str(p.estop_cause);
  }
}

RunState read_state(Reader& r) {
  RunState s;
  r.key("done");
  s.done = r.u32();
  r.key("streams");
  for (std::uint32_t n = r.u32(); n-- > 0;) {
    r.key("stream");
    std::string name = r.str();
    RngStream::State st;
    for (auto& word : st.words) word = r.u64();
    st.spare = r.f64();
    st.has_spare = r.flag();
    s.streams.emplace_back(std::move(name), st);
  }
  r.key("rules");
  s.rules = r.str();
  r.key("counters");
  for (const auto field : kCounterFields) s.counters.*field = r.u64();
  r.key("files");
  for (std::uint32_t n = r.u32(); n-- > 0;) {
    r.key("file");
    FileMark f;
    f.name = r.str();
    f.bytes = r.u64();
    f.sha256 = r.str();
    s.files.push_back(std::move(f));
  }
  r.key("drawn");
  for (std::uint32_t n = r.u32(); n-- > 0;) {
    r.key("point");
    PathPoint p;
    p.trial = r.u32();
    p.cycle = r.u32();
    p.time = SimTime::from_ns(r.i64());
    p.x_m = r.f64();
    p.y_m = r.f64();
    p.heading_rad = r.f64();
    p.condition = r.str();
    p.action = r.str();
    p.outcome = r.str();
    p.estop_cause = r.str();
    s.drawn.push_back(std::move(p));
  }
  return s;
}

} // namespace

std::string checkpoint_text(const Checkpoint& c) {
  Writer w;
  w.key("dqlcs-checkpoint").u64(2);
  w.key("tool").str(c.tool);
  w.key("cwd").str(c.cwd);
  write_args(w, c.args);
  w.key("scenario_sha256").str(c.scenario_sha256);
  w.key("includes").u64(c.includes.size());
  for (const auto& [file, hash] : c.includes) w.str(file).str(hash);
  w.key("load_rules_sha256").str(c.load_rules_sha256);
  write_state(w, c.state);
  return w.finish();
}

std::optional<Checkpoint> parse_checkpoint(std::string_view text, std::string& error) {
  // The last line hashes all before it: check that first, then read the records.
  const auto verified = records::verified_body(text, kMagic, "dqlcs checkpoint", error);
  if (!verified) return std::nullopt;
  const std::string_view body = *verified;
  try {
    Reader r(body);
    Checkpoint c;
    r.key("dqlcs-checkpoint");
    r.u64();
    r.key("tool");
    c.tool = r.str();
    r.key("cwd");
    c.cwd = r.str();
    c.args = read_args(r);
    r.key("scenario_sha256");
    c.scenario_sha256 = r.str();
    r.key("includes");
    for (std::uint32_t n = r.u32(); n-- > 0;) {
      std::string file = r.str();
      c.includes.emplace_back(std::move(file), r.str());
    }
    r.key("load_rules_sha256");
    c.load_rules_sha256 = r.str();
    c.state = read_state(r);
    r.finish();
    return c;
  } catch (const Damaged& e) {
    error = fmt::format("the checkpoint is malformed at {}", e.what());
    return std::nullopt;
  }
}

} // namespace dqlcs::app
