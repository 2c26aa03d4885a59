#pragma once
// `cosmik-bench --report DIR`: Table I in the paper's layout, each of our cells beside the paper's
// (markdown and LaTeX), and the data the report's figures are drawn from by
// tools/plot_report.py (the distance to the obstacles over time per scenario and method, and
// the CDF of planning time).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/bench/report.hpp"

namespace cosmik::bench {

/// The table as markdown: one row per run, "ours (paper)" in each metric column.
[[nodiscard]] std::string paperTableMarkdown(const std::vector<RunRecord>& runs);
/// The same table as a LaTeX tabular (booktabs), as the paper sets it.
[[nodiscard]] std::string paperTableLatex(const std::vector<RunRecord>& runs);
/// For the figures: per run its scenario, method, every planning step's wall time and its
/// trials' trajectory CSVs (RunRecord::trajectory_csvs).
[[nodiscard]] nlohmann::json reportFigureData(const std::vector<RunRecord>& runs);

}  // namespace cosmik::bench
