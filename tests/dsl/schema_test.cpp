#include "../tools/mini_json.hpp"
#include "dqlcs/dsl/scenario.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

using namespace dqlcs;

namespace {

/// The schema of the table at `path` (keys, and "[]" for an array of tables' entries).
nlohmann::json table_schema(const nlohmann::json& schema, std::initializer_list<const char*> path) {
  nlohmann::json t = schema;
  for (const std::string key : path) {
    if (key == "[]") {
      t = t.at("anyOf").at(0).at("items"); // the array form; the other patches by name
      continue;
    }
    t = t.at("properties").at(key);
  }
  return t;
}

} // namespace

TEST_CASE("schema: every table the reader reads is in it, closed to keys it does not read", "[dsl]") {
  const auto schema = nlohmann::json::parse(dsl::scenario_json_schema());
  CHECK(schema.at("$schema") == "http://json-schema.org/draft-07/schema#");
  CHECK(schema.at("additionalProperties") == false);
  // Deep tables, reached only through arrays of tables and sub-tables.
  const auto fov = table_schema(schema, {"robot", "groups", "[]", "sonar"}).at("properties").at("fov_deg");
  CHECK(fov.at("type") == "number");
  CHECK(fov.at("exclusiveMinimum") == 0);
  CHECK(fov.at("maximum") == 179);
  const auto term = table_schema(schema, {"sessions", "[]", "costs", "terms", "[]"});
  CHECK(term.at("additionalProperties") == false);
  CHECK(term.at("properties").contains("per_unit"));
  CHECK(table_schema(schema, {"robots", "[]", "down"}).at("properties").contains("from_s"));
  CHECK(table_schema(schema, {"robots", "[]", "down"}).at("properties").contains("from_trial"));
  // Each learner kind's keys, and the choices the reader checks.
  const auto learner = table_schema(schema, {"learner"}).at("properties");
  for (const char* key : {"alpha", "board_size", "population", "ga_period"}) CHECK(learner.contains(key));
  CHECK(learner.at("learner").at("enum") == nlohmann::json::array({"qlcs", "bba", "xcs"}));
  CHECK(learner.at("alpha").at("minimum") == 0);
  CHECK(learner.at("alpha").at("maximum") == 1);
  // A condition's labels are the user's keys, each a string.
  CHECK(table_schema(schema, {"modules", "[]", "labels", "conditions"}).at("additionalProperties").at("type") ==
        "string");
  // A robot's own tables are the scenario's.
  CHECK(table_schema(schema, {"robots", "[]"}).at("properties").at("learner").at("$ref") == "#/properties/learner");
  CHECK(schema.at("properties").contains("include"));
}

TEST_CASE("schema: docs/scenario.schema.json is what dqlcs schema prints", "[dsl]") {
  std::ifstream in(std::string(DQLCS_SOURCE_DIR) + "/docs/scenario.schema.json", std::ios::binary);
  std::ostringstream copy;
  copy << in.rdbuf();
  CHECK(copy.str() == dsl::scenario_json_schema()); // else: dqlcs schema > docs/scenario.schema.json
}
