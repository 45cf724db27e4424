#pragma once
// DIR/report.html: one self-contained page per sweep that opens from the
// file system with no network: what was run; the headline table and the
// paired changes against yaw_velocity (the numbers of summary.md); the
// paper's claims of Sec. V-A beside ours with a verdict (tools/report/claims.hpp);
// the figures inline as PNG data; every collision encounter in a sortable,
// filterable table with a link to its clip; the per-run table; and the
// ablation table when the sweep has variants. CSS and a small sorting and
// filtering script inline; clips linked by relative path. Deterministic:
// made twice from the same sweep, the page differs in its "generated" line
// only.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tools/report/report.hpp"
#include "tools/experiment/summary.hpp"

namespace asaa::tools {

/// What the page is made from, read from the sweep folder.
struct HtmlReportInputs {
  std::vector<SummaryRow> rows;                            // summary.csv
  std::map<std::string, std::string> sweep;                // sweep.json (empty when absent)
  std::string experiment_yaml;                             // experiment.yaml (empty when absent)
  std::string wall_clock_csv;                              // wall_clock.csv (empty when absent)
  std::vector<std::pair<std::string, std::string>> figures;  // (name, PNG bytes), in order
  std::string figures_note;                                // why there are none, when none
  // run id -> collisions.csv parsed (header first); runs without the file are absent
  std::map<std::string, std::vector<std::vector<std::string>>> collisions;
  // run id -> encounter number (1-based row of collisions.csv) -> clip path relative to DIR
  std::map<std::string, std::map<int, std::string>> clips;
  std::string generated;  // the one line that changes between two makings (a UTC time)
};

/// The page's text.
std::string ReportHtml(const HtmlReportInputs& in, const ReportOptions& options);

/// Reads the inputs from DIR (figures: the PNG files given, relative to DIR)
/// and writes DIR/report.html; returns its path.
std::string WriteReportHtml(const std::string& dir, const ReportOptions& options,
                            const std::vector<std::string>& figures, const std::string& figures_note);

/// Base64 (RFC 4648, padded) of bytes.
std::string Base64(const std::string& bytes);

/// Text with &, <, >, " and ' escaped for HTML.
std::string HtmlEscape(const std::string& text);

}  // namespace asaa::tools
