#pragma once
// A small strict JSON parser for tests (RFC 8259 values; numbers as double). Throws on bad input.
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace dqlcs::test {

struct Json {
  using Array = std::vector<Json>;
  using Object = std::map<std::string, Json>;
  std::variant<std::nullptr_t, bool, double, std::string, std::shared_ptr<Array>, std::shared_ptr<Object>> v;

  const Object& object() const { return *std::get<std::shared_ptr<Object>>(v); }
  const Array& array() const { return *std::get<std::shared_ptr<Array>>(v); }
  const std::string& str() const { return std::get<std::string>(v); }
  double num() const { return std::get<double>(v); }
  const Json& at(const std::string& k) const { return object().at(k); }
  bool has(const std::string& k) const { return object().count(k) != 0; }
};

class JsonParser {
public:
  explicit JsonParser(const std::string& s) : s_(s) {}
  Json parse() {
    Json j = value();
    ws();
    if (p_ != s_.size()) fail("trailing characters");
    return j;
  }

private:
  [[noreturn]] void fail(const char* what) {
    throw std::runtime_error(std::string("json: ") + what + " at " + std::to_string(p_));
  }
  void ws() {
    while (p_ < s_.size() && (s_[p_] == ' ' || s_[p_] == '\n' || s_[p_] == '\r' || s_[p_] == '\t')) ++p_;
  }
  char peek() {
    ws();
    if (p_ >= s_.size()) fail("unexpected end");
    return s_[p_];
  }
  void expect(char c) {
    if (peek() != c) fail("unexpected character");
    ++p_;
  }
  Json value() {
    const char c = peek();
    if (c == '{') return object();
    if (c == '[') return array();
    if (c == '"') return Json{string()};
    if (s_.compare(p_, 4, "true") == 0) {
      p_ += 4;
      return Json{true};
    }
    if (s_.compare(p_, 5, "false") == 0) {
      p_ += 5;
      return Json{false};
    }
    if (s_.compare(p_, 4, "null") == 0) {
      p_ += 4;
      return Json{nullptr};
    }
    return number();
  }
  Json number() {
    const std::size_t start = p_;
    if (s_[p_] == '-') ++p_;
    if (p_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[p_]))) fail("bad number");
    while (p_ < s_.size() &&
           (std::isdigit(static_cast<unsigned char>(s_[p_])) || s_[p_] == '.' || s_[p_] == 'e' || s_[p_] == 'E' ||
            s_[p_] == '+' || s_[p_] == '-'))
      ++p_;
    return Json{std::strtod(s_.substr(start, p_ - start).c_str(), nullptr)};
  }
  std::string string() {
    expect('"');
    std::string out;
    while (true) {
      if (p_ >= s_.size()) fail("unterminated string");
      const char c = s_[p_++];
      if (c == '"') break;
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in string");
      if (c == '\\') {
        if (p_ >= s_.size()) fail("bad escape");
        const char e = s_[p_++];
        if (e == 'u') {
          if (p_ + 4 > s_.size()) fail("bad \\u escape");
          out += static_cast<char>(std::strtol(s_.substr(p_, 4).c_str(), nullptr, 16));
          p_ += 4;
        } else if (e == 'n')
          out += '\n';
        else if (e == 't')
          out += '\t';
        else if (e == '"' || e == '\\' || e == '/')
          out += e;
        else
          fail("bad escape");
      } else {
        out += c;
      }
    }
    return out;
  }
  Json array() {
    expect('[');
    auto a = std::make_shared<Json::Array>();
    if (peek() == ']') {
      ++p_;
      return Json{a};
    }
    while (true) {
      a->push_back(value());
      if (peek() == ',') {
        ++p_;
        continue;
      }
      expect(']');
      return Json{a};
    }
  }
  Json object() {
    expect('{');
    auto o = std::make_shared<Json::Object>();
    if (peek() == '}') {
      ++p_;
      return Json{o};
    }
    while (true) {
      ws();
      std::string k = string();
      expect(':');
      (*o)[k] = value();
      if (peek() == ',') {
        ++p_;
        continue;
      }
      expect('}');
      return Json{o};
    }
  }
  const std::string& s_;
  std::size_t p_ = 0;
};

} // namespace dqlcs::test
