#include "dqlcs/dsl/scenario.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

using namespace dqlcs::dsl;

namespace {
std::string approach() {
  std::ifstream in(std::string(DQLCS_SOURCE_DIR) + "/scenarios/thesis/approach_goal.toml");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
} // namespace

TEST_CASE("dsl overrides: KEY=VALUE parses and sets integers, floats and booleans", "[dsl]") {
  const auto o = parse_override("timing.modem_baud=1200");
  REQUIRE(o);
  CHECK(o->key == "timing.modem_baud");
  CHECK(o->value == "1200");
  CHECK_FALSE(parse_override("timing.modem_baud"));
  CHECK_FALSE(parse_override("=3"));
  const auto r = load_scenario(approach(), "a.toml",
                               {{"timing.modem_baud", "1200"}, {"timing.hold_s", "0.5"}, {"learner.learning", "false"}});
  for (const auto& e : r.errors) FAIL(e.to_string());
  REQUIRE(r.ok());
  CHECK(r.value->world.timing.modem.baud == 1200);
  CHECK(r.value->world.timing.hold == dqlcs::SimTime::from_ms(500));
  CHECK_FALSE(r.value->arch.modules[0].params.learning);
}

TEST_CASE("dsl overrides: an override is checked like the file - unknown keys and bad values are errors", "[dsl]") {
  auto r = load_scenario(approach(), "a.toml", {{"timing.modem_bawd", "1200"}});
  REQUIRE_FALSE(r.ok());
  CHECK(r.errors[0].message == "unknown key 'modem_bawd' in [timing]");
  r = load_scenario(approach(), "a.toml", {{"timing.hold_s", "slow"}});
  REQUIRE_FALSE(r.ok());
  CHECK(r.errors[0].message == "timing.hold_s must be a number, not a string");
  r = load_scenario(approach(), "a.toml", {{"scenario.name.x", "1"}});
  REQUIRE_FALSE(r.ok());
  CHECK(r.errors[0].message == "cannot set scenario.name.x: 'name' is not a table");
}
