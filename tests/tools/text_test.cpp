// The text helpers every output shares (tools/app/src/output/text.cpp).
#include "dqlcs/app/output/text.hpp"

#include <catch2/catch.hpp>

#include <string>

using dqlcs::app::xml_escape;

TEST_CASE("text: xml_escape escapes markup and quotes, in elements and attributes alike", "[tools]") {
  CHECK(xml_escape("<b>a & \"b\" 'c'</b>") == "&lt;b&gt;a &amp; &quot;b&quot; 'c'&lt;/b&gt;");
  CHECK(xml_escape("plain name") == "plain name");
}

TEST_CASE("text: xml_escape keeps UTF-8 and replaces what no XML file may hold", "[tools]") {
  const std::string fffd = "\xEF\xBF\xBD";
  CHECK(xml_escape("Curly \xC3\xA9 \xE2\x86\x92 \xF0\x9F\xA4\x96") == "Curly \xC3\xA9 \xE2\x86\x92 \xF0\x9F\xA4\x96");
  CHECK(xml_escape(std::string("a\0b", 3)) == "a" + fffd + "b"); // NUL
  CHECK(xml_escape("a\x01\x1f\x7f"
                   "b") == "a" + fffd + fffd + fffd + "b");
  CHECK(xml_escape("tab\tnew\nline\r") == "tab\tnew\nline\r");
  CHECK(xml_escape("\xFF") == fffd);                                  // never a UTF-8 byte
  CHECK(xml_escape("\xC3") == fffd);                                  // a sequence cut short
  CHECK(xml_escape("\xC0\xAF") == fffd + fffd);                       // an overlong '/'
  CHECK(xml_escape("\xED\xA0\x80") == fffd + fffd + fffd);            // a surrogate
  CHECK(xml_escape("\xF4\x90\x80\x80") == fffd + fffd + fffd + fffd); // past U+10FFFF
}
