// The JSON Schema of the scenario language, from the reader's own key table: a probe document is
// read with a KeyRecorder (reader.hpp), each table the reader asks for is added to it empty and
// it is read again, until the reader asks for no table it lacks; once for each learner kind,
// whose keys differ. Every key, kind, bound and choice in the schema is thus one the reader
// checks; none is written twice.
#include "reader.hpp"

#include <fmt/format.h>

#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace dqlcs::dsl {
namespace {

/// The table at `place` ("/world/beacons[]": the first entry of world's beacons) of `doc`, made
/// as needed.
toml::table& table_at(toml::table& doc, const std::string& place) {
  toml::table* t = &doc;
  std::istringstream parts(place);
  for (std::string part; std::getline(parts, part, '/');) {
    if (part.empty()) continue; // the leading '/'
    if (part.ends_with("[]")) {
      part.resize(part.size() - 2);
      if (!t->contains(part) || !t->get(part)->is_array()) t->insert_or_assign(part, toml::array{toml::table{}});
      toml::array& a = *t->get(part)->as_array();
      if (a.empty() || !a[0].is_table()) a.clear(), a.push_back(toml::table{});
      t = a[0].as_table();
    } else {
      if (!t->contains(part) || !t->get(part)->is_table()) t->insert_or_assign(part, toml::table{});
      t = t->get(part)->as_table();
    }
  }
  return *t;
}

/// Reads `doc` until the reader asks for no table or array of tables the document lacks, each
/// added empty (so that the reader goes into it); `learner` in each learner table.
void probe(toml::table& doc, KeyRecorder& rec, const std::string& learner) {
  for (int round = 0; round < 64; ++round) {
    table_at(doc, "/learner").insert_or_assign("learner", learner);
    table_at(doc, "/modules[]").insert_or_assign("learner", learner);
    rec.root(doc);
    std::vector<Diagnostic> errors; // the probe is no scenario: its errors say nothing
    Diags d("schema", errors);
    d.record_keys(&rec);
    ScenarioSpec s;
    read_document(doc, s, d, "");
    bool grew = false;
    for (const auto& [place, keys] : rec.tables())
      for (const auto& [key, shape] : keys) {
        if (place == "?") continue;
        const bool table = shape.kinds.count("table") != 0 && shape.kinds.count("labels") == 0;
        const bool tables = shape.kinds.count("tables") != 0;
        if (!table && !tables) continue;
        toml::table& t = table_at(doc, place);
        if (t.contains(key)) continue;
        table_at(doc, place + "/" + key + (tables ? "[]" : ""));
        grew = true;
      }
    if (!grew) return;
  }
}

std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20)
      out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
    else
      out += c;
  }
  return out + "\"";
}

class SchemaWriter {
public:
  explicit SchemaWriter(const KeyRecorder& rec) : tables_(rec.tables()) {}

  /// The object schema of the table at `place`: its keys, and no other.
  std::string object(const std::string& place, const std::string& indent) const {
    const auto it = tables_.find(place);
    std::string props;
    if (it != tables_.end())
      for (const auto& [key, shape] : it->second)
        props += fmt::format("{}{}  {}: {}", props.empty() ? "" : ",\n", indent, quoted(key),
                             value(place, key, shape, indent + "  "));
    if (place.empty()) // read before the reader, where includes are merged (scenario_document.cpp)
      props += fmt::format(",\n{}  \"include\": {{\"description\": \"a scenario file (or an array of them) whose "
                           "tables this one is merged over, its path relative to this file\", \"anyOf\": "
                           "[{{\"type\": \"string\"}}, {{\"type\": \"array\", \"items\": {{\"type\": \"string\"}}}}]}}",
                           indent);
    return fmt::format("{{\n{0}  \"type\": \"object\",\n{0}  \"additionalProperties\": false,\n{0}  \"properties\": "
                       "{{\n{1}\n{0}  }}\n{0}}}",
                       indent, props);
  }

private:
  std::string value(const std::string& place, const std::string& key, const KeyShape& k,
                    const std::string& indent) const {
    // A robot's own tables are the scenario's: the same schema as at the top level.
    if (place == "/robots[]")
      for (const char* own : kRobotOwnKeys)
        if (key == own) return fmt::format("{{\"$ref\": \"#/properties/{}\"}}", key);
    const auto has = [&](const char* kind) { return k.kinds.count(kind) != 0; };
    if (has("labels")) return R"({"type": "object", "additionalProperties": {"type": "string"}})";
    if (has("tables")) { // an array of tables, or, over an included file's, a table of patches by name
      const std::string entry = object(place + "/" + key + "[]", indent);
      return fmt::format("{{\"anyOf\": [{{\"type\": \"array\", \"items\": {0}}}, {{\"type\": \"object\", "
                         "\"additionalProperties\": {0}}}]}}",
                         entry);
    }
    if (has("table")) return object(place + "/" + key, indent);
    if (has("strings")) return R"({"type": "array", "items": {"type": "string"}})";
    if (has("pair")) return R"({"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2})";
    std::string type;
    if (has("integer") && !has("number"))
      type = "\"integer\"";
    else if (has("number"))
      type = "\"number\"";
    else if (has("string"))
      type = "\"string\"";
    else if (has("boolean"))
      type = "\"boolean\"";
    else if (has("array"))
      type = "\"array\"";
    if (type.empty()) return "{}"; // read by hand (a number or a string; [first, last]): any value
    std::string out = "{\"type\": " + type;
    if (!k.choices.empty()) {
      out += ", \"enum\": [";
      for (std::size_t i = 0; i < k.choices.size(); ++i) out += (i == 0 ? "" : ", ") + quoted(k.choices[i]);
      out += "]";
    }
    if (!k.minimum.empty())
      out += fmt::format(", \"{}\": {}", k.exclusive_minimum ? "exclusiveMinimum" : "minimum", k.minimum);
    if (!k.maximum.empty()) out += fmt::format(", \"maximum\": {}", k.maximum);
    return out + "}";
  }

  const std::map<std::string, std::map<std::string, KeyShape>>& tables_;
};

} // namespace

std::string scenario_json_schema() {
  KeyRecorder rec;
  toml::table doc;
  for (const char* learner : {"qlcs", "bba", "xcs"}) probe(doc, rec, learner);
  // A robot's down span of simulated time is read instead of its span of trials.
  table_at(doc, "/robots[]/down").insert_or_assign("from_s", 1.0);
  probe(doc, rec, "qlcs");
  const std::string body = SchemaWriter(rec).object("", "");
  return "{\n  \"$schema\": \"http://json-schema.org/draft-07/schema#\",\n  \"title\": \"dqlcs scenario\",\n"
         "  \"description\": \"A dqlcs scenario (TOML), as dqlcs check reads it: every key, its type, bounds and "
         "choices. Generated by dqlcs schema from the reader's own key table; cross-references (a module's inputs, "
         "a sensor's name) are checked by dqlcs check alone.\",\n" +
      body.substr(2) + "\n";
}

} // namespace dqlcs::dsl
