#include "dqlcs/app/output/json.hpp"

#include <catch2/catch.hpp>

#include <limits>

using dqlcs::SimTime;
using dqlcs::app::Json;
using dqlcs::app::json_number;
using dqlcs::app::json_seconds;
using dqlcs::app::json_text;

TEST_CASE("json: a number that is not finite is null, an integral one has no fraction", "[tools]") {
  CHECK(json_text(json_number(std::numeric_limits<double>::quiet_NaN())) == "null\n");
  CHECK(json_text(json_number(std::numeric_limits<double>::infinity())) == "null\n");
  CHECK(json_text(json_number(-std::numeric_limits<double>::infinity())) == "null\n");
  CHECK(json_text(json_number(14.0)) == "14\n");
  CHECK(json_text(json_number(8.14)) == "8.14\n");
  CHECK(json_text(json_number(1e-05)) == "1e-05\n");
  CHECK(json_text(json_number(1e300)) == "1e+300\n"); // beyond the exact integers: a double as it is
}

TEST_CASE("json: seconds read back as the nine-decimal text of the nanosecond clock would", "[tools]") {
  const SimTime t = SimTime::from_ns(1'231'142'535'641);
  CHECK(json_text(json_seconds(t)) == "1231.142535641\n");
  CHECK(Json::parse(json_text(json_seconds(t))).get<double>() == std::stod("1231.142535641"));
  CHECK(json_text(json_seconds(SimTime::from_ns(1'500'000'000))) == "1.5\n");
}

TEST_CASE("json: the layout opens the levels and the members asked for, and no more", "[tools]") {
  const Json j = {{"format", "x/1"}, {"rows", {{{"a", 1}}, {{"a", 2}}}}, {"link", {{"lost", 0}, {"sent", 3}}}};
  CHECK(json_text(j) ==
        "{\n  \"format\": \"x/1\",\n  \"rows\": [{\"a\": 1}, {\"a\": 2}],\n"
        "  \"link\": {\"lost\": 0, \"sent\": 3}\n}\n");
  CHECK(json_text(j, 1, {"rows"}) ==
        "{\n  \"format\": \"x/1\",\n  \"rows\": [\n    {\"a\": 1},\n    {\"a\": 2}\n  ],\n"
        "  \"link\": {\"lost\": 0, \"sent\": 3}\n}\n");
  CHECK(json_text(Json::object()) == "{}\n");
  CHECK(json_text(Json{{"empty", Json::array()}}, 2) == "{\n  \"empty\": []\n}\n");
}

TEST_CASE("json: strings keep UTF-8, escape control characters and survive bytes that are not UTF-8", "[tools]") {
  CHECK(json_text(Json("µ \"q\" \n\x01")) == "\"µ \\\"q\\\" \\n\\u0001\"\n");
  const std::string text = json_text(Json("a\xff"
                                          "b")); // a command line's stray byte: U+FFFD, not an exception
  CHECK(text ==
        "\"a\xef\xbf\xbd"
        "b\"\n");
  CHECK_NOTHROW(Json::parse(text));
}
