#include "dqlcs/app/measure/shard.hpp"

#include "dqlcs/app/output/records.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <numeric>

#include <pthread.h>
#include <sys/signalfd.h>
#include <unistd.h>

namespace dqlcs::app {
namespace {

using records::Damaged;
using records::Reader;
using records::Writer;

constexpr std::string_view kShardMagic = "dqlcs-shard 1";
constexpr std::string_view kRunMagic = "dqlcs-run 1";

void write_strings(Writer& w, std::string_view key, const std::vector<std::string>& v) {
  w.key(key).u64(v.size());
  for (const auto& s : v) w.str(s);
}

std::vector<std::string> read_strings(Reader& r, std::string_view key) {
  r.key(key);
  std::vector<std::string> v;
  for (std::uint32_t n = r.u32(); n-- > 0;) v.push_back(r.str());
  return v;
}

} // namespace

std::string shard_manifest_text(const ShardManifest& m) {
  Writer w;
  w.key("dqlcs-shard").u64(1);
  w.key("tool").str(m.tool);
  w.key("cwd").str(m.cwd);
  w.key("shard").u64(m.index).u64(m.count);
  write_strings(w, "scenarios", m.scenarios);
  write_strings(w, "sets", m.sets);
  w.key("seeds").str(m.seeds);
  w.key("trials").u64(m.trials ? 1 : 0).u64(m.trials.value_or(0));
  w.key("settings").u64(m.last).f64(m.criterion).u64(m.bootstrap);
  w.key("hashes").u64(m.hashes.size());
  for (const auto& h : m.hashes) {
    w.key("scenario").str(h.name).str(h.sha256).u64(h.includes.size());
    for (const auto& [file, hash] : h.includes) w.str(file).str(hash);
  }
  return w.finish();
}

std::optional<ShardManifest> parse_shard_manifest(std::string_view text, std::string& error) {
  const auto body = records::verified_body(text, kShardMagic, "dqlcs shard manifest", error);
  if (!body) return std::nullopt;
  try {
    Reader r(*body);
    ShardManifest m;
    r.key("dqlcs-shard");
    r.u64();
    r.key("tool");
    m.tool = r.str();
    r.key("cwd");
    m.cwd = r.str();
    r.key("shard");
    m.index = r.u32();
    m.count = r.u32();
    if (m.count == 0 || m.index >= m.count) r.fail("a shard index out of range");
    m.scenarios = read_strings(r, "scenarios");
    m.sets = read_strings(r, "sets");
    r.key("seeds");
    m.seeds = r.str();
    r.key("trials");
    if (r.flag())
      m.trials = r.u32();
    else
      r.u32();
    r.key("settings");
    m.last = r.u32();
    m.criterion = r.f64();
    m.bootstrap = r.u32();
    r.key("hashes");
    for (std::uint32_t n = r.u32(); n-- > 0;) {
      r.key("scenario");
      ShardManifest::Scenario h;
      h.name = r.str();
      h.sha256 = r.str();
      for (std::uint32_t k = r.u32(); k-- > 0;) {
        std::string file = r.str();
        h.includes.emplace_back(std::move(file), r.str());
      }
      m.hashes.push_back(std::move(h));
    }
    r.finish();
    return m;
  } catch (const Damaged& e) {
    error = fmt::format("the shard manifest is malformed at {}", e.what());
    return std::nullopt;
  }
}

bool same_sweep(const ShardManifest& a, const ShardManifest& b) {
  ShardManifest x = a;
  x.index = b.index;
  return shard_manifest_text(x) == shard_manifest_text(b);
}

double expected_cost(const dsl::ScenarioModel& m) {
  double cycles = 0.0;
  for (std::size_t i = 0; i < m.plan.sessions.size(); ++i)
    cycles += static_cast<double>(m.plan.sessions[i].trials) * m.learning[i].max_cycles;
  return cycles * static_cast<double>(m.arch.modules.size() + 1);
}

std::vector<std::size_t> shard_runs(const std::vector<dsl::ScenarioModel>& models, std::size_t seeds,
                                    std::uint32_t index, std::uint32_t count) {
  std::vector<std::size_t> order(models.size() * seeds);
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto cost = [&](std::size_t k) { return expected_cost(models[k / seeds]); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
  std::vector<double> load(count, 0.0);
  std::vector<std::size_t> mine;
  for (const std::size_t k : order) {
    const auto least = static_cast<std::uint32_t>(std::min_element(load.begin(), load.end()) - load.begin());
    load[least] += cost(k);
    if (least == index) mine.push_back(k);
  }
  std::sort(mine.begin(), mine.end());
  return mine;
}

std::string run_file_path(const std::string& dir, const std::string& scenario, std::uint64_t seed) {
  return (std::filesystem::path(dir) / "runs" / scenario / fmt::format("seed-{}.run", seed)).string();
}

std::string run_file_text(const RunFile& f) {
  Writer w;
  w.key("dqlcs-run").u64(1);
  w.key("tool").str(f.tool);
  w.key("scenario").str(f.scenario).str(f.sha256);
  write_strings(w, "sets", f.sets);
  w.key("seed").u64(f.seed);
  w.key("metrics").u64(f.digest.metrics.size());
  for (const double v : f.digest.metrics) w.f64(v);
  w.key("trials").u64(f.digest.trials.size());
  for (const auto& [cycles, outcome] : f.digest.trials) w.u64(cycles).u64(static_cast<std::uint64_t>(outcome));
  w.key("trial_rows").str(f.digest.trial_rows);
  w.key("modules").u64(f.digest.rules.size());
  for (std::size_t k = 0; k < f.digest.rules.size(); ++k) {
    w.key("module").u64(f.digest.rules[k].size());
    for (std::size_t i = 0; i < f.digest.rules[k].size(); ++i)
      w.f64(f.digest.rules[k][i].q).u64(f.digest.rules[k][i].visits).u64(f.digest.best[k][i] ? 1 : 0);
  }
  return w.finish();
}

std::optional<RunFile> parse_run_file(std::string_view text, std::string& error) {
  const auto body = records::verified_body(text, kRunMagic, "dqlcs run file", error);
  if (!body) return std::nullopt;
  try {
    Reader r(*body);
    RunFile f;
    r.key("dqlcs-run");
    r.u64();
    r.key("tool");
    f.tool = r.str();
    r.key("scenario");
    f.scenario = r.str();
    f.sha256 = r.str();
    f.sets = read_strings(r, "sets");
    r.key("seed");
    f.seed = r.u64();
    r.key("metrics");
    for (std::uint32_t n = r.u32(); n-- > 0;) f.digest.metrics.push_back(r.f64());
    r.key("trials");
    for (std::uint32_t n = r.u32(); n-- > 0;) {
      const std::uint32_t cycles = r.u32();
      const std::uint64_t outcome = r.u64();
      if (outcome > static_cast<std::uint64_t>(Outcome::breakdown)) r.fail("an unknown trial outcome");
      f.digest.trials.emplace_back(cycles, static_cast<Outcome>(outcome));
    }
    r.key("trial_rows");
    f.digest.trial_rows = r.str();
    r.key("modules");
    for (std::uint32_t n = r.u32(); n-- > 0;) {
      r.key("module");
      std::vector<Classifier> rules;
      std::vector<bool> best;
      for (std::uint32_t k = r.u32(); k-- > 0;) {
        Classifier c;
        c.q = r.saved_value();
        c.visits = r.u64();
        rules.push_back(c);
        best.push_back(r.flag());
      }
      f.digest.rules.push_back(std::move(rules));
      f.digest.best.push_back(std::move(best));
    }
    r.finish();
    return f;
  } catch (const Damaged& e) {
    error = fmt::format("the run file is malformed at {}", e.what());
    return std::nullopt;
  }
}

std::string run_file_mismatch(const RunFile& f, const ScenarioSweep& s, const std::vector<std::string>& sets,
                              std::uint64_t seed) {
  if (f.tool != kToolVersion) return fmt::format("it was written by {}, not {}", f.tool, kToolVersion);
  if (f.scenario != s.model.name || f.sha256 != s.sha256)
    return fmt::format("it is a run of scenario '{}' with sha256 {}, not '{}' with {}", f.scenario, f.sha256,
                       s.model.name, s.sha256);
  if (f.sets != sets) return "it was run with other --set overrides";
  if (f.seed != seed) return fmt::format("it is the run of seed {}, not {}", f.seed, seed);
  if (f.digest.metrics.size() != s.columns.names.size())
    return fmt::format("it has {} metrics, not {}", f.digest.metrics.size(), s.columns.names.size());
  if (f.digest.trials.size() != s.curve.size())
    return fmt::format("it has {} trials, not {}", f.digest.trials.size(), s.curve.size());
  if (f.digest.rules.size() != s.rules.size()) return "its rule bases are not the scenario's";
  for (std::size_t k = 0; k < s.rules.size(); ++k)
    if (f.digest.rules[k].size() != s.rules[k].classifiers.size()) return "its rule bases are not the scenario's";
  return {};
}

StopSignals::StopSignals() {
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, &old_mask_);
  fd_ = ::signalfd(-1, &stop, SFD_NONBLOCK | SFD_CLOEXEC);
}

StopSignals::~StopSignals() {
  if (fd_ >= 0) ::close(fd_);
  pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
}

int StopSignals::received() {
  signalfd_siginfo info{};
  while (got_ == 0 && fd_ >= 0 && ::read(fd_, &info, sizeof info) == static_cast<::ssize_t>(sizeof info))
    got_ = static_cast<int>(info.ssi_signo);
  return got_;
}

} // namespace dqlcs::app
