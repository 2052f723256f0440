#include "dqlcs/core/classifier.hpp"

#include <catch2/catch.hpp>

using namespace dqlcs;

TEST_CASE("classifier: ternary conditions match with # as don't care", "[core]") {
  const auto c = Condition::parse("1#0");
  REQUIRE(c);
  CHECK(c->to_string() == "1#0");
  CHECK(c->specificity() == 2);
  CHECK(c->matches(0b100));
  CHECK(c->matches(0b110));
  CHECK_FALSE(c->matches(0b101));
  CHECK_FALSE(c->matches(0b000));
  CHECK_FALSE(Condition::parse("10x"));
  CHECK(Condition::exact(0b011, 3).to_string() == "011");
}

TEST_CASE("classifier: enumerate_all numbers rules as Tables 6.3 and 6.4 do", "[core]") {
  const RuleBase rb = RuleBase::enumerate_all(3, 2, 0.0);
  REQUIRE(rb.size() == 32);
  // Classifier #10 (1-based) of Table 6.3 is "010 01".
  CHECK(rb[9].condition.to_string() == "010");
  CHECK(bit_string(rb[9].action, 2) == "01");
  CHECK(rb[31].condition.to_string() == "111");
  CHECK(rb[31].action == 3);
  std::vector<std::uint32_t> e;
  rb.eligible(0b101, e);
  CHECK(e == std::vector<std::uint32_t>{20, 21, 22, 23});
}
