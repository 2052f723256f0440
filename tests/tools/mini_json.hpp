#pragma once
// Tests read what dqlcs writes with nlohmann::json's parser, which is strict (RFC 8259: no NaN,
// no Infinity, no trailing commas, no comments), through the few accessors the tests use. Each
// throws on a value of another type or a missing key, so a malformed file fails its test.
#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dqlcs::test {

struct Json {
  nlohmann::json j;

  [[nodiscard]] std::vector<Json> array() const {
    if (!j.is_array()) throw std::runtime_error("json: not an array: " + j.dump());
    std::vector<Json> out;
    for (const auto& e : j) out.push_back({e});
    return out;
  }
  [[nodiscard]] std::string str() const { return j.get<std::string>(); }
  [[nodiscard]] double num() const {
    if (!j.is_number()) throw std::runtime_error("json: not a number: " + j.dump());
    return j.get<double>();
  }
  [[nodiscard]] Json at(const std::string& k) const { return {j.at(k)}; }
  [[nodiscard]] bool has(const std::string& k) const { return j.is_object() && j.contains(k); }
  [[nodiscard]] bool is_null() const { return j.is_null(); }
  [[nodiscard]] bool is_bool() const { return j.is_boolean(); }
};

class JsonParser {
public:
  explicit JsonParser(std::string s) : s_(std::move(s)) {}
  [[nodiscard]] Json parse() const { return {nlohmann::json::parse(s_)}; }

private:
  std::string s_;
};

} // namespace dqlcs::test
