#pragma once
// `asaa report DIR`: DIR/summary.md from DIR/summary.csv: per scenario x
// variant x paradigm the mean of each metric with a 95% percentile
// bootstrap interval, the paired relative change of every paradigm against
// yaw_velocity on the same seeds, the failed runs, links to videos and
// stills when runs have them, and figures (DIR/figures/*.png, drawn by
// tools/report/report_figures.py from DIR/figures/stats.csv and causes.csv); and
// DIR/report.html, the same and more on one self-contained page
// (tools/report/report_html.hpp).

#include <string>
#include <vector>

#include "tools/experiment/experiment_config.hpp"
#include "tools/experiment/stats.hpp"
#include "tools/experiment/summary.hpp"

namespace asaa::tools {

struct ReportOptions {
  BootstrapOptions bootstrap;                  // 4000 resamples, 95%, seed 1
  std::string reference_paradigm = "yaw_velocity";  // of the paired changes
  bool figures = true;                         // run tools/report/report_figures.py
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

/// The runs of one scenario x variant x paradigm, in summary order (the one grouping, summary.hpp).
using ReportGroup = RowGroup;

/// `base` with a seed of its own for one table cell or claim (FNV-1a of
/// `key`), so each interval is reproducible whatever else the sweep holds.
BootstrapOptions CellOptions(const BootstrapOptions& base, const std::string& key);

/// The mean of a column over a group's runs that did not fail, with its
/// bootstrap interval seeded per cell (the numbers of summary.md).
Interval GroupMean(const ReportGroup& g, const std::string& column, const BootstrapOptions& options);
/// The paired relative change of g against ref on their common seeds (summary.md's).
Interval GroupChange(const ReportGroup& g, const ReportGroup& ref, const std::string& column,
                     const BootstrapOptions& options);
/// The sum of a column over a group's runs that did not fail.
double GroupTotal(const ReportGroup& g, const std::string& column);
/// "%.<digits>f" with "n/a" for NaN and no "-0.00".
std::string Fixed(double v, int digits);
/// "mean [lo, hi]", or "n/a".
std::string FormatInterval(const Interval& iv, int digits);
/// "-83% [-90%, -70%]", or why there is none.
std::string FormatChange(const Interval& iv);
/// "+12%" of a fraction 0.12, "n/a" when not finite.
std::string Percent(double v);

/// The Markdown of summary.md for these rows (deterministic: no dates, no
/// wall-clock values unless `wall_clock_csv` text is given). `figures` are
/// PNG names relative to the report folder; `media` lines list videos/stills.
std::string ReportMarkdown(const std::vector<SummaryRow>& rows, const ReportOptions& options,
                           const std::vector<std::string>& figures = {},
                           const std::vector<std::string>& media = {},
                           const std::string& wall_clock_csv = "");

/// DIR/figures/stats.csv: scenario,variant,paradigm,metric,mean,lo,hi,n.
std::string FigureStatsCsv(const std::vector<SummaryRow>& rows, const BootstrapOptions& options);

/// DIR/figures/causes.csv: scenario,variant,paradigm,cause,total,runs (the
/// collisions per cause summed over the runs that did not fail).
std::string FigureCausesCsv(const std::vector<SummaryRow>& rows);

/// The rows with, for every variant that shares runs (ExperimentVariant's
/// share_from), a copy of each row of the variant it shares from for the
/// paradigms it does not run, relabelled with its name (run id unchanged),
/// so that its tables and claims pair against those runs.
std::vector<SummaryRow> WithSharedRuns(const std::vector<SummaryRow>& rows,
                                       const std::vector<ExperimentVariant>& variants);
/// DIR/summary.csv with the shared runs of DIR/experiment.yaml (when present).
std::vector<SummaryRow> ReadReportRows(const std::string& dir);

/// The paper's claims, one row per claim and a verdict column per variant,
/// with the sentence that says which variant reproduces what (Markdown).
std::string ClaimsMarkdown(const std::vector<SummaryRow>& rows, const ReportOptions& options);
/// That sentence alone.
std::string ClaimsSentence(const std::vector<SummaryRow>& rows, const ReportOptions& options);

/// The table of the time without a path (by reason and place) and of the
/// map's true and false occupied voxels, per scenario x variant x paradigm.
std::string HoverMarkdown(const std::vector<SummaryRow>& rows);
/// DIR/figures/hover.csv: scenario,variant,paradigm,column,mean,runs.
std::string HoverCsv(const std::vector<SummaryRow>& rows);

/// One row of the sensitivity forest: the paired change of collisions while
/// moving of `asaa` against the reference paradigm in one scenario x variant.
struct ForestRow {
  std::string scenario, variant;
  Interval change;
  SignFlip test;
  double paper_change = 0.0;  // the paper's figure for this scenario (NaN: none)
};
/// Every scenario x variant with both paradigms, in first-appearance order.
std::vector<ForestRow> SensitivityForest(const std::vector<SummaryRow>& rows, const ReportOptions& options);
/// DIR/figures/forest.csv: scenario,variant,change,lo,hi,n,p,paper.
std::string ForestCsv(const std::vector<ForestRow>& forest);

/// Writes DIR/summary.md and DIR/report.html (and the figures when
/// possible); returns the path of report.html. Notes (e.g. "matplotlib
/// missing") go to `log`.
std::string WriteReport(const std::string& dir, const ReportOptions& options, std::ostream& log);

/// `asaa report DIR`: WriteReport, then on `os` the claims' verdicts per
/// variant (ClaimsMarkdown) and the path of report.html (the last line).
void Report(const std::string& dir, const ReportOptions& options, std::ostream& os, std::ostream& log);

/// tools/report/report_figures.py of this build (ASAA_SOURCE_DIR, else beside the
/// binary's parent folder); empty when not found.
std::string FindFiguresScript();

}  // namespace asaa::tools
