// Holland's bucket brigade on the robot (learner = "bba", #9): the economy adds up on every thesis
// scenario, its rows chain, no classifier pays without winning, and rule bases keep their kind.
#include "../scratch_dir.hpp"
#include "app/rules_io.hpp"
#include "test_support.hpp"

#include "dqlcs/core/stats.hpp"

#include <catch2/catch.hpp>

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
      app::RunSettings rs;
      rs.observer = &books;
      const app::RunResult r = app::run_scenario(m, rs);
      CHECK(books.qlcs_updates == 0);
      books.check_rows();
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
  app::RunSettings rs;
  rs.observer = &books;
  const app::RunResult r = app::run_scenario(m, rs);
  books.check_rows();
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
