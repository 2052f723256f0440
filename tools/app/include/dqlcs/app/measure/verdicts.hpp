#pragma once
// Verdicts: a claim, what the runs measured, the statistic and the rule applied, and whether it
// holds — what `dqlcs report` writes for chapter 6 and for an experiment file alike, as
// verdicts.json (format dqlcs-verdicts/1), data/verdicts.csv and the page's verdict table.
#include "dqlcs/app/measure/compare.hpp"
#include "dqlcs/app/output/json.hpp"

#include "dqlcs/core/stats.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace dqlcs::app {

/// One claim and what the runs say of it.
struct Verdict {
  std::string id;        ///< e.g. "locate.best_rule.001"
  std::string group;     ///< Monolithic, Holistic, ... (chapter 6); the metric (an experiment)
  std::string source;    ///< § and figure or table; an experiment file's claim: its file:line
  std::string thesis;    ///< the claim in words (the thesis's, or the experiment file's)
  std::string measured;  ///< the value with its spread, in words
  Json measured_json;    ///< the same as a JSON object
  std::string statistic; ///< the statistic used
  std::string rule;      ///< when the claim is taken to hold
  bool holds = false;
};

/// "median [q1-q3]" with `decimals`; "never" for an infinite value.
std::string summary_text(const Summary& s, int decimals = 1);
/// {"n": .., "median": .., "q1": .., "q3": ..}
Json summary_json(const Summary& s);
/// `summary` with "median_ci": [lo, hi] added: the median's bootstrap interval.
Json with_median_ci(Json summary, const Interval& ci);
/// A two-arm claim's value: {"metric", <a_key>: summary, <b_key>: summary, "u", "p", "a12",
/// "median_difference_ci": [lo, hi]}.
Json pair_json(const std::string& metric, const std::string& a_key, const Summary& a, const std::string& b_key,
               const Summary& b, const MannWhitney& t, const Interval& difference_ci);
/// "two-sided Mann-Whitney U of A vs B over seeds: U = .., p = .., A12 = .. (magnitude)"
std::string mann_whitney_text(const MannWhitney& t, std::string_view a, std::string_view b);

/// verdicts.json: {"format": "dqlcs-verdicts/1", "tool", then the members of `fields` (an
/// object) in their order, "verdicts": [...], one verdict a line}.
std::string verdicts_json(const std::vector<Verdict>& verdicts, const Json& fields);
/// data/verdicts.csv: id,group,source,holds,measured,statistic,rule,thesis
std::string verdicts_csv(const std::vector<Verdict>& verdicts);
/// The page's verdict table; `claim_header` heads the claim's words ("thesis", "claim").
std::string verdicts_table_html(const std::vector<Verdict>& verdicts, std::string_view claim_header);
/// The verdicts as a Markdown table (claim, measured, statistic, holds), for a document.
std::string verdicts_markdown(const std::vector<Verdict>& verdicts);
/// Several comparisons' CSV under one header (compare --format csv's columns).
std::string comparisons_csv(const std::vector<Comparison>& comps);

/// The report page's head: a self-contained page (its Content-Security-Policy forbids every
/// fetch) with the report's style, up to and including <body>.
std::string page_head(std::string_view title);

} // namespace dqlcs::app
