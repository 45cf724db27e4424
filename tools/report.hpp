#pragma once
// `asaa report DIR`: DIR/summary.md from DIR/summary.csv: per scenario x
// variant x paradigm the mean of each metric with a 95% percentile
// bootstrap interval, the paired relative change of every paradigm against
// yaw_velocity on the same seeds, the failed runs, links to videos and
// stills when runs have them, and figures (DIR/figures/*.png, drawn by
// tools/report_figures.py from DIR/figures/stats.csv).

#include <string>
#include <vector>

#include "tools/stats.hpp"
#include "tools/sweep.hpp"

namespace asaa::tools {

struct ReportOptions {
  BootstrapOptions bootstrap;                  // 4000 resamples, 95%, seed 1
  std::string reference_paradigm = "yaw_velocity";  // of the paired changes
  bool figures = true;                         // run tools/report_figures.py
  std::string figures_script;                  // empty: found beside the sources
};

/// One metric of the report: its summary.csv column and its label.
struct ReportMetric {
  std::string column;
  std::string label;
  bool count = false;    // an event count: the total is shown too
  bool paired = false;   // in the paired-change table
};

/// The metrics of the report, in table order.
const std::vector<ReportMetric>& ReportMetrics();

/// The Markdown of summary.md for these rows (deterministic: no dates, no
/// wall-clock values unless `wall_clock_csv` text is given). `figures` are
/// PNG names relative to the report folder; `media` lines list videos/stills.
std::string ReportMarkdown(const std::vector<SummaryRow>& rows, const ReportOptions& options,
                           const std::vector<std::string>& figures = {},
                           const std::vector<std::string>& media = {},
                           const std::string& wall_clock_csv = "");

/// DIR/figures/stats.csv: scenario,variant,paradigm,metric,mean,lo,hi,n.
std::string FigureStatsCsv(const std::vector<SummaryRow>& rows, const BootstrapOptions& options);

/// Writes DIR/summary.md (and the figures when possible); returns the path
/// of summary.md. Notes (e.g. "matplotlib missing") go to `log`.
std::string WriteReport(const std::string& dir, const ReportOptions& options, std::ostream& log);

/// tools/report_figures.py of this build (ASAA_SOURCE_DIR, else beside the
/// binary's parent folder); empty when not found.
std::string FindFiguresScript();

}  // namespace asaa::tools
