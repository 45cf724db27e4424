#pragma once
// The summary of a sweep: DIR/summary.csv, one row per planned run in
// run-list order (run_id, variant, the metric columns of metrics.json less
// the wall-clock ones, so it is reproducible; a planned run with no result
// gets status "missing"), and DIR/wall_clock.csv (per run: wall_time_s,
// real_time_factor, process wall time, peak RSS). What report and regress read.

#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace asaa::tools {

struct PlannedRun;  // tools/experiment/experiment.hpp

/// One row of summary.csv: the run id, its variant and metric name -> text.
struct SummaryRow {
  std::string run_id;
  std::string variant;
  std::string scenario;  // the run-id stem (scenario name)
  std::string paradigm;
  int seed = 0;
  std::map<std::string, std::string> values;
  [[nodiscard]] double Number(const std::string& key) const;  // NaN when absent or not a number
  [[nodiscard]] bool Failed() const;   // status "failed" or "missing" (or none)
  [[nodiscard]] bool Missing() const;  // status "missing": planned, no result
};

/// The rows of one scenario x variant x paradigm.
struct RowGroup {
  std::string scenario, variant, paradigm;
  std::vector<const SummaryRow*> rows;  // into the rows given, in their order
  /// The runs that did not fail.
  [[nodiscard]] std::vector<const SummaryRow*> Ok() const;
  [[nodiscard]] int FailedCount() const;
};
/// The groups of these rows, in first-appearance order.
std::vector<RowGroup> GroupRows(const std::vector<SummaryRow>& rows);

/// The columns of summary.csv: run_id, variant, MetricColumns() less wall-clock.
std::vector<std::string> SummaryColumns();
/// Reads DIR/summary.csv; throws std::runtime_error.
std::vector<SummaryRow> ReadSummary(const std::string& path);
/// Splits a run id into its parts; false when it is not of the form.
bool ParseRunId(const std::string& id, std::string* scenario, std::string* paradigm,
                std::string* variant, int* seed);

/// The table per scenario x variant x paradigm: runs, failed, means.
void PrintSweepTable(const std::vector<SummaryRow>& rows, std::ostream& os);

/// Writes DIR/summary.csv and DIR/wall_clock.csv for `runs` from their
/// folders; returns the rows. A run without a folder holding metrics.json
/// gets a summary row with status "missing" (run id, variant, paradigm, seed,
/// config hash and a failure_reason) and no wall-clock row.
std::vector<SummaryRow> WriteSummary(const std::string& out_dir, const std::vector<PlannedRun>& runs);

}  // namespace asaa::tools
