#include "dqlcs/app/measure/verdicts.hpp"

#include "dqlcs/app/output/text.hpp"
#include "dqlcs/app/version.hpp"

#include <fmt/format.h>

#include <cmath>

namespace dqlcs::app {

std::string summary_text(const Summary& s, int decimals) {
  const auto f = [&](double x) { return std::isinf(x) ? std::string("never") : fmt::format("{:.{}f}", x, decimals); };
  return fmt::format("{} [{}-{}]", f(s.median), f(s.q1), f(s.q3));
}

Json summary_json(const Summary& s) {
  return {{"n", s.n}, {"median", json_number(s.median)}, {"q1", json_number(s.q1)}, {"q3", json_number(s.q3)}};
}

Json with_median_ci(Json summary, const Interval& ci) {
  summary["median_ci"] = {json_number(ci.lo), json_number(ci.hi)};
  return summary;
}

Json pair_json(const std::string& metric, const std::string& a_key, const Summary& a, const std::string& b_key,
               const Summary& b, const MannWhitney& t, const Interval& difference_ci) {
  Json j = {{"metric", metric}};
  j[a_key] = summary_json(a);
  j[b_key] = summary_json(b);
  j["u"] = json_number(t.u);
  j["p"] = json_number(t.p);
  j["a12"] = json_number(t.a12);
  j["median_difference_ci"] = {json_number(difference_ci.lo), json_number(difference_ci.hi)};
  return j;
}

std::string mann_whitney_text(const MannWhitney& t, std::string_view a, std::string_view b) {
  return fmt::format("two-sided Mann-Whitney U of {} vs {} over seeds: U = {:.1f}, p = {}, A12 = {:.3f} ({})", a, b,
                     t.u, p_value_text(t.p), t.a12, a12_magnitude(t.a12));
}

std::string verdicts_json(const std::vector<Verdict>& verdicts, const Json& fields) {
  Json j = {{"format", "dqlcs-verdicts/1"}, {"tool", kToolVersion}};
  for (const auto& [key, value] : fields.items()) j[key] = value;
  Json all = Json::array();
  for (const Verdict& v : verdicts)
    all.push_back({{"id", v.id},
                   {"group", v.group},
                   {"source", v.source},
                   {"thesis", v.thesis},
                   {"measured", v.measured},
                   {"value", v.measured_json},
                   {"statistic", v.statistic},
                   {"rule", v.rule},
                   {"holds", v.holds}});
  j["verdicts"] = std::move(all);
  return json_text(j, 1, {"verdicts"}); // one verdict a line
}

std::string verdicts_csv(const std::vector<Verdict>& verdicts) {
  std::string out = "id,group,source,holds,measured,statistic,rule,thesis\n";
  for (const Verdict& v : verdicts)
    out += fmt::format("{},{},{},{},{},{},{},{}\n", csv_field(v.id), csv_field(v.group), csv_field(v.source),
                       v.holds ? "true" : "false", csv_field(v.measured), csv_field(v.statistic), csv_field(v.rule),
                       csv_field(v.thesis));
  return out;
}

std::string verdicts_table_html(const std::vector<Verdict>& verdicts, std::string_view claim_header) {
  std::string html = fmt::format("<table><tr><th>claim</th><th>{}</th><th>measured</th><th>statistic</th>"
                                 "<th>rule</th><th>holds</th></tr>\n",
                                 claim_header);
  for (const Verdict& v : verdicts)
    html +=
        fmt::format("<tr class=\"{}\"><td><code>{}</code><br>{}</td><td>“{}”</td><td>{}</td><td>{}</td><td>{}</td>"
                    "<td class=\"v\">{}</td></tr>\n",
                    v.holds ? "holds" : "fails", xml_escape(v.id), xml_escape(v.source), xml_escape(v.thesis),
                    xml_escape(v.measured), xml_escape(v.statistic), xml_escape(v.rule), v.holds ? "holds" : "fails");
  return html + "</table>\n";
}

std::string verdicts_markdown(const std::vector<Verdict>& verdicts) {
  const auto cell = [](std::string text) { // no line break, '|' escaped
    std::string out;
    for (const char c : text) out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
    return out;
  };
  std::string md = "| claim | measured | statistic | holds |\n|---|---|---|---|\n";
  for (const Verdict& v : verdicts)
    md += fmt::format("| `{}` | {} | {} | {} |\n", v.id, cell(v.measured), cell(v.statistic),
                      v.holds ? "holds" : "**fails**");
  return md;
}

std::string comparisons_csv(const std::vector<Comparison>& comps) {
  std::string out;
  for (std::size_t i = 0; i < comps.size(); ++i) {
    std::string csv = format_comparison(comps[i], Format::csv);
    if (i > 0) csv.erase(0, csv.find('\n') + 1); // one header
    out += csv;
  }
  return out;
}

std::string page_head(std::string_view title) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      // The page is self-contained: it may fetch nothing at all, and a browser reports any attempt.
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src "
      "'unsafe-inline'\">\n<title>{}</title>\n"
      "<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}}"
      "table{{border-collapse:collapse;margin:1em 0;font-size:13px}}td,th{{border:1px solid #ccc;padding:3px "
      "6px;vertical-align:top}}"
      "th{{background:#f3f3f3}}tr.holds td.v{{background:#e3f4e3}}tr.fails td.v{{background:#f8e0e0}}tr.best "
      "td{{background:#eef6ff}}"
      "figure{{margin:1.5em "
      "0}}figcaption{{font-size:13px;color:#444}}pre{{font-size:12px;overflow-x:auto}}</style>\n</head>\n<body>\n",
      xml_escape(title));
}

} // namespace dqlcs::app
