// Holland's bucket brigade on the robot (learner = "bba", #9): the economy adds up on every thesis
// scenario, its rows chain, no classifier pays without winning, and rule bases keep their kind.
#include "../scratch_dir.hpp"
#include "dqlcs/app/running/rule_file.hpp"
#include "test_support.hpp"

#include "dqlcs/core/stats.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

using namespace dqlcs;
namespace fs = std::filesystem;

namespace {

/// The key `key` of every module of `plain`, as --set names it.
std::vector<dsl::Override> on_every_module(const dsl::ScenarioModel& plain, const std::string& key,
                                           const std::string& value) {
  std::vector<dsl::Override> o;
  for (const auto& d : plain.arch.modules)
    o.push_back({(plain.arch.modules.size() == 1 ? std::string("learner.") : "modules." + d.name + ".") + key, value});
  return o;
}

/// Every module of a thesis scenario switched to the bucket brigade, as --set would.
dsl::ScenarioModel by_bucket_brigade(const std::string& file, std::uint64_t seed,
                                     const std::vector<dsl::Override>& extra = {}) {
  auto o = on_every_module(test::shipped(file, seed), "learner", "bba");
  o.insert(o.end(), extra.begin(), extra.end());
  return test::shipped(file, seed, o);
}

/// Keeps every economy row and checks each as it comes.
class Books final : public UpdateObserver {
public:
  void on_update(const UpdateRecord& /*r*/) override { ++qlcs_updates; }
  void on_economy(const EconomyRecord& r) override {
    auto& last = strength[{*r.module, r.classifier}];
    // A classifier's rows chain: this one starts where its last one ended (a newborn from 0).
    if (r.event == EconomyRecord::Event::born ? r.before != 0.0
                                              : seen.count({*r.module, r.classifier}) != 0 && r.before != last)
      ++broken_chains;
    seen.insert({*r.module, r.classifier});
    last = r.after;
    // No classifier pays a bid without having won in that tick.
    if (r.bid_paid > 0.0 && !r.won) ++paid_without_winning;
    if (!(r.after >= 0.0) || !std::isfinite(r.after)) ++bad_strengths;
    auto& m = by_module[*r.module];
    m.change += r.after - r.before;
    m.payoff += r.payoff;
    m.taxes += r.taxes;
    m.bids += r.bid_paid;
    m.received += r.received;
    ++rows;
  }
  struct Sums {
    double change = 0, payoff = 0, taxes = 0, bids = 0, received = 0;
  };
  std::map<std::string, Sums> by_module;
  std::map<std::pair<std::string, std::uint32_t>, double> strength;
  std::set<std::pair<std::string, std::uint32_t>> seen;
  std::size_t rows = 0, qlcs_updates = 0, broken_chains = 0, paid_without_winning = 0, bad_strengths = 0;
  void check_rows() const {
    CHECK(broken_chains == 0);
    CHECK(paid_without_winning == 0);
    CHECK(bad_strengths == 0);
  }
};

/// Runs `m` with `books` keeping every economy row, and checks the rows.
app::RunResult run_keeping_books(const dsl::ScenarioModel& m, Books& books) {
  app::RunSettings rs;
  rs.observer = &books;
  app::RunResult r = app::run_scenario(m, rs);
  books.check_rows();
  return r;
}

} // namespace

TEST_CASE("bba: on every thesis scenario (and Peer, three layers) the books balance: strength changes by payoff minus "
          "taxes, payments are "
          "transfers, and only winners pay",
          "[tools]") {
  for (const char* file :
       {"scenarios/thesis/approach_goal.toml", "scenarios/thesis/locate_goal.toml", "scenarios/thesis/monolithic.toml",
        "scenarios/thesis/holistic.toml", "scenarios/thesis/seek_goal_modular.toml",
        // and the other architectures: Peer, three layers
        "scenarios/examples/peer.toml", "scenarios/examples/three_layers.toml"}) {
    INFO(file);
    for (const bool through_world : {true, false}) {
      const auto plain = test::shipped(file, 3);
      std::vector<dsl::Override> extra =
          on_every_module(plain, "environment_suppliers", through_world ? "true" : "false");
      // Every tax at work; the head tax (a row for every classifier every tick) on the small lists only.
      for (const auto& [key, value] : {std::pair{"head_tax", "0.001"}, {"bid_tax", "0.01"}, {"producer_tax", "0.0001"}})
        if (std::string(key) != "head_tax" || (plain.arch.modules.size() == 1 && plain.arch.condition_bits(0) <= 3))
          for (auto& o : on_every_module(plain, key, value)) extra.push_back(std::move(o));
      const auto m = by_bucket_brigade(file, 3, extra);
      Books books;
      const app::RunResult r = run_keeping_books(m, books);
      CHECK(books.qlcs_updates == 0);
      CHECK(books.rows > 100);
      for (std::uint32_t u = 0; u < m.arch.modules.size(); ++u) {
        const BucketBrigade& e = r.agent->learners()[u].bba().economy();
        const auto g = e.ledger();
        const auto& s = books.by_module[m.arch.modules[u].name];
        INFO(m.arch.modules[u].name);
        const double scale = std::max(1.0, g.start + g.payoff + g.born);
        // The list's strength now = at the start + payoff − taxes − the bids paid for the
        // detectors' messages (rule discovery is off here: no births, no deaths).
        CHECK(e.total_strength() == Approx(g.start + g.payoff - g.taxes - g.to_detectors).margin(1e-9 * scale));
        CHECK(s.change == Approx(e.total_strength() - g.start).margin(1e-9 * scale));
        CHECK(s.payoff == Approx(g.payoff).margin(1e-9 * scale));
        CHECK(s.taxes == Approx(g.taxes).margin(1e-9 * scale));
        CHECK(g.taxes > 0.0);
        // Transfers: what consumers paid arrived at their suppliers, but for the detectors' share.
        CHECK(s.bids - s.received == Approx(g.to_detectors).margin(1e-9 * scale));
        if (through_world)
          CHECK(s.received > 0.0);
        else
          CHECK(s.received == 0.0); // one-step lists of external classifiers: no internal chain at all
      }
    }
  }
}

TEST_CASE("bba: with rule discovery the books balance through births and deaths", "[tools]") {
  const auto m = by_bucket_brigade("scenarios/thesis/locate_goal.toml", 5,
                                   {{"learner.rules", "cover"},
                                    {"learner.capacity", "12"},
                                    {"learner.ga_period", "20"},
                                    {"learner.mutation", "0.05"}});
  Books books;
  const app::RunResult r = run_keeping_books(m, books);
  const BucketBrigade& e = r.agent->learners()[0].bba().economy();
  const auto g = e.ledger();
  CHECK(e.classifiers().size() <= 12);
  CHECK(g.births[0] > 0); // cover detector
  CHECK(g.births[2] > 0); // genetic
  CHECK(g.deaths > 0);
  CHECK(g.start == 0.0);
  CHECK(e.total_strength() == Approx(g.payoff - g.taxes - g.to_detectors + g.born - g.died).margin(1e-6));
  CHECK(books.by_module["locate"].change == Approx(e.total_strength()).margin(1e-6));
}

TEST_CASE("bba: with the chaining operator the books balance, its pairs couple, and the rule file keeps their tags",
          "[tools]") {
  const auto m = test::shipped("scenarios/examples/bba_chaining.toml", 5);
  Books books;
  const app::RunResult r = run_keeping_books(m, books);
  const BucketBrigade& e = r.agent->learners()[0].bba().economy();
  const auto g = e.ledger();
  CHECK(g.births[3] > 0);
  CHECK(g.births[3] % 2 == 0); // pairs
  CHECK(g.births[0] + g.births[1] + g.births[2] == 0);
  const double scale = std::max(1.0, g.start + g.payoff + g.born);
  CHECK(e.total_strength() ==
        Approx(g.payoff - g.taxes - g.to_detectors + g.start + g.born - g.died).margin(1e-9 * scale));
  CHECK(books.by_module["monolithic"].change == Approx(e.total_strength() - g.start).margin(1e-9 * scale));
  // The list as the operator left it: the enumerated classifiers read the detectors' message
  // only; each pair's first half posts a message of its own (a second half copied from an
  // internal classifier posts that one's), and some classifier reads every internal message.
  const auto& list = e.classifiers();
  REQUIRE(list.size() == 1024 + g.births[3]);
  std::set<std::uint32_t> messages, firsts;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (i < 1024) CHECK(list[i].conditions.front().reads == MessageTag::detector);
    if (list[i].external) continue;
    messages.insert(list[i].action.bits);
    if (i >= 1024 && (i - 1024) % 2 == 0) CHECK(firsts.insert(list[i].action.bits).second);
    CHECK(std::any_of(list.begin(), list.end(), [&](const BbaClassifier& c) {
      return c.conditions.back().reads == MessageTag::internal && c.conditions.back().bits == list[i].action.bits;
    }));
  }
  CHECK(firsts.size() == g.births[3] / 2);
  CHECK(messages == firsts);
  // Saved and loaded: the tags, the chaining births and every strength come back exactly.
  const std::string saved = app::save_rules(m, *r.agent);
  CHECK(saved.find(",1025,d:") != std::string::npos);
  CHECK(saved.find(" i:") != std::string::npos);
  const auto back = app::load_rules(saved, "r.rules", m);
  for (const auto& err : back.errors) FAIL(err.to_string());
  REQUIRE(back.ok());
  DqlcsAgent fresh = app::make_agent(m);
  app::install_rules(*back.value, fresh, true);
  CHECK(app::save_rules(m, fresh) == saved);
  CHECK(fresh.learners()[0].bba().economy().ledger() == g);
  // A ledger from before the shared column still loads, with nothing shared.
  const std::string row = fmt::format(",{},{},{},{},0\n", g.births[1], g.births[2], g.births[3], g.deaths);
  REQUIRE(g.shared == 0.0);
  std::string pre_sharing = saved;
  const std::string head = "cover_detector,cover_effector,genetic,chaining,deaths,shared";
  pre_sharing.replace(pre_sharing.find(head), head.size(), "cover_detector,cover_effector,genetic,chaining,deaths");
  REQUIRE(pre_sharing.rfind(row) != std::string::npos);
  pre_sharing.replace(pre_sharing.rfind(row), row.size(),
                      fmt::format(",{},{},{},{}\n", g.births[1], g.births[2], g.births[3], g.deaths));
  const auto before_sharing = app::load_rules(pre_sharing, "pre-sharing.rules", m);
  for (const auto& err : before_sharing.errors) FAIL(err.to_string());
  REQUIRE(before_sharing.ok());
  CHECK(*before_sharing.value->bba.front().ledger == g);
  // And one from before the chaining column too, with no chaining births.
  std::string old = saved;
  old.replace(old.find(head), head.size(), "cover_detector,cover_effector,genetic,deaths");
  const auto at = old.rfind(row);
  REQUIRE(at != std::string::npos);
  old.replace(at, row.size(), fmt::format(",{},{},{}\n", g.births[1], g.births[2], g.deaths));
  const auto legacy = app::load_rules(old, "old.rules", m);
  for (const auto& err : legacy.errors) FAIL(err.to_string());
  REQUIRE(legacy.ok());
  CHECK(legacy.value->bba.front().ledger->births[3] == 0);
  // A condition with a tag other than d: or i: is refused at its field.
  std::string bad = saved;
  bad.replace(bad.find(",1,d:"), 5, ",1,x:");
  const auto refused = app::load_rules(bad, "bad.rules", m);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.errors.front().message.find("after d: when it reads the detectors' message only") != std::string::npos);
}

TEST_CASE("bba: a saved rule base loads back into the bucket brigade, and not into a Q-learner", "[tools]") {
  const auto m = by_bucket_brigade("scenarios/thesis/approach_goal.toml", 2);
  const app::RunResult r = app::run_scenario(m, {});
  const std::string saved = app::save_rules(m, *r.agent);
  CHECK(saved.find("module,learner,classifier,condition,action,tag,strength,wins,born\napproach,bba,1,000,000,") !=
        std::string::npos);
  const auto back = app::load_rules(saved, "r.rules", m);
  for (const auto& e : back.errors) FAIL(e.to_string());
  REQUIRE(back.ok());
  REQUIRE(back.value->bba.size() == 1);
  DqlcsAgent fresh = app::make_agent(m);
  app::install_rules(*back.value, fresh, true);
  CHECK(app::save_rules(m, fresh) == saved); // every strength, win and the ledger, exactly
  // A strength of 1e308 (an edited file) is refused at its field: it would turn the run into inf.
  std::string edited = saved;
  const std::size_t row = edited.find("\napproach,bba,1,") + 1;
  std::size_t field = row;
  for (int k = 0; k < 6; ++k) field = edited.find(',', field) + 1;
  edited.replace(field, edited.find(',', field) - field, "1e308");
  const auto huge = app::load_rules(edited, "r.rules", m);
  REQUIRE_FALSE(huge.ok());
  CHECK(huge.errors.front().message.find("\"1e308\" is not a finite number >= 0 within +-1e30") != std::string::npos);
  CHECK(huge.errors.front().loc.column == field - row + 1);
  // Into the same scenario learning by Q: an error at the row's module, naming both kinds.
  const auto q = test::shipped("scenarios/thesis/approach_goal.toml", 2);
  const auto wrong = app::load_rules(saved, "r.rules", q);
  REQUIRE_FALSE(wrong.ok());
  const std::string e = wrong.errors.front().to_string();
  CHECK(e.rfind("r.rules:5:1: error: module 'approach' has learner = \"qlcs\"", 0) == 0);
  CHECK(e.find("this is a bba row") != std::string::npos);
  // And a Q-learner's rule base into the bucket brigade.
  const app::RunResult rq = app::run_scenario(q, {});
  const auto other = app::load_rules(app::save_rules(q, *rq.agent), "q.rules", m);
  REQUIRE_FALSE(other.ok());
  CHECK(other.errors.front().message.find("module 'approach' has learner = \"bba\"") != std::string::npos);
}

TEST_CASE("bba: the rule table shows strength, specificity, wins and births, and dqlcs rules prints it", "[tools]") {
  const auto m = by_bucket_brigade("scenarios/thesis/approach_goal.toml", 1);
  const app::RunResult r = app::run_scenario(m, {});
  const std::string csv = app::rules_csv(m, *r.agent, 0);
  CHECK(csv.rfind("classifier,condition,action,tag,strength,specificity,wins,born,best,interpretation\n"
                  "1,000,000,external,10,1,0,0,1,\"If goal is 0 units away, forward fast\"\n",
                  0) == 0);
  const fs::path file = test::scratch_dir("dqlcs-bba-rules") / "rules-approach.csv";
  fs::create_directories(file.parent_path());
  std::ofstream(file) << csv;
  std::vector<std::string> errors;
  app::RuleFilter best;
  best.best = true;
  const std::string printed = app::print_rule_tables(file.string(), errors, best);
  fs::remove_all(file.parent_path());
  CHECK(errors.empty());
  CHECK(printed.find("Holland's bucket brigade") != std::string::npos);
  CHECK(printed.find("strength    wins") != std::string::npos);
  // One best rule per condition: 8 conditions.
  CHECK(std::count(printed.begin(), printed.end(), '*') == 8 + 1);
}
