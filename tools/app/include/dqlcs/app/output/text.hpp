#pragma once
// Text helpers shared by the output writers: CSV quoting, XML escaping, numbers, exact seconds
// (JSON: output/json.hpp).
#include "dqlcs/core/sim_time.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dqlcs::app {

/// A CSV field, quoted (RFC 4180) when it holds a comma, a quote or a newline.
std::string csv_field(std::string_view s);
/// The fields of one CSV line (RFC 4180 quoting; a quoted field may hold commas and "" quotes).
std::vector<std::string> csv_split(std::string_view line);
/// A row's first columns, which a robot's own files and a group's share: "trial," and, in a
/// group's file, the robot's name after it ("trial,robot,"); `robot` empty: a robot's own file.
std::string trial_columns(std::uint64_t trial, std::string_view robot);
/// Text for XML and HTML, in an element or a "-quoted attribute (every one dqlcs writes): & < > "
/// escaped, and what no XML 1.0
/// document may hold (a control character but tab, newline and carriage return; a byte that is
/// not UTF-8) replaced by U+FFFD, so that any name gives a well-formed file.
std::string xml_escape(std::string_view s);
/// A number for CSV: shortest round-trip form; empty when not finite (not applicable, never reached).
std::string csv_number(double v);
/// A p-value for people: 4 decimals, or scientific below 1e-4; "< 1e-300" where it underflows to 0.
std::string p_value_text(double p);
/// Seconds with all nine decimals of the nanosecond clock: exact, locale-free.
std::string exact_seconds(SimTime t);

} // namespace dqlcs::app
