#include "tools/experiment/summary.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <ostream>
#include <set>
#include <stdexcept>

#include "sim/io/file.hpp"
#include "sim/io/json.hpp"
#include "sim/meters/metrics.hpp"
#include "tools/experiment/csv.hpp"
#include "tools/experiment/experiment.hpp"

namespace asaa::tools {

namespace fs = std::filesystem;

double SummaryRow::Number(const std::string& key) const {
  const auto it = values.find(key);
  if (it == values.end() || it->second.empty()) return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str()) return std::numeric_limits<double>::quiet_NaN();
  return v;
}

bool SummaryRow::Failed() const {
  const auto it = values.find("status");
  return it == values.end() || it->second == "failed" || it->second == "missing";
}

bool SummaryRow::Missing() const {
  const auto it = values.find("status");
  return it != values.end() && it->second == "missing";
}

std::vector<const SummaryRow*> RowGroup::Ok() const {
  std::vector<const SummaryRow*> ok;
  for (const SummaryRow* r : rows) {
    if (!r->Failed()) ok.push_back(r);
  }
  return ok;
}

int RowGroup::FailedCount() const { return static_cast<int>(rows.size() - Ok().size()); }

std::vector<RowGroup> GroupRows(const std::vector<SummaryRow>& rows) {
  std::vector<RowGroup> groups;
  for (const SummaryRow& r : rows) {
    auto it = std::find_if(groups.begin(), groups.end(), [&](const RowGroup& g) {
      return g.scenario == r.scenario && g.variant == r.variant && g.paradigm == r.paradigm;
    });
    if (it == groups.end()) {
      groups.push_back(RowGroup{r.scenario, r.variant, r.paradigm, {}});
      it = groups.end() - 1;
    }
    it->rows.push_back(&r);
  }
  return groups;
}

std::vector<std::string> SummaryColumns() {
  std::vector<std::string> c = {"run_id", "variant"};
  for (const std::string& m : sim::MetricColumns()) {
    if (m == "wall_time_s" || m == "real_time_factor") continue;
    c.push_back(m);
  }
  return c;
}

bool ParseRunId(const std::string& id, std::string* scenario, std::string* paradigm,
                std::string* variant, int* seed) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t k = id.find("__", start);
    parts.push_back(id.substr(start, k == std::string::npos ? std::string::npos : k - start));
    if (k == std::string::npos) break;
    start = k + 2;
  }
  if (parts.size() != 4 || parts[3].size() < 2 || parts[3][0] != 's') return false;
  for (std::size_t i = 1; i < parts[3].size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(parts[3][i]))) return false;
  }
  *scenario = parts[0];
  *paradigm = parts[1];
  *variant = parts[2];
  *seed = std::atoi(parts[3].c_str() + 1);
  return true;
}

std::vector<SummaryRow> ReadSummary(const std::string& path) {
  const std::vector<std::vector<std::string>> rows = ParseCsv(sim::ReadTextFile(path));
  if (rows.empty() || rows[0].size() < 2 || rows[0][0] != "run_id") {
    throw std::runtime_error(path + ": not a summary.csv (no run_id column)");
  }
  const std::vector<std::string>& header = rows[0];
  std::vector<SummaryRow> out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].size() == 1 && rows[i][0].empty()) continue;
    if (rows[i].size() != header.size()) {
      throw std::runtime_error(path + ":" + std::to_string(i + 1) + ": expected " +
                               std::to_string(header.size()) + " fields, got " +
                               std::to_string(rows[i].size()));
    }
    SummaryRow r;
    for (std::size_t c = 0; c < header.size(); ++c) r.values[header[c]] = rows[i][c];
    r.run_id = r.values["run_id"];
    r.variant = r.values["variant"];
    std::string variant;
    if (!ParseRunId(r.run_id, &r.scenario, &r.paradigm, &variant, &r.seed)) {
      r.scenario = r.values["scenario"];
      r.paradigm = r.values["paradigm"];
      r.seed = std::atoi(r.values["seed"].c_str());
    }
    out.push_back(r);
  }
  return out;
}

namespace {

// the row of a planned run from its folder: its metrics.json, or a row
// with status "missing" when it has none
SummaryRow RowOfRun(const std::string& dir, const PlannedRun& r, bool missing) {
  SummaryRow row;
  if (missing) {
    // planned, no result: a row that says so, never a silent gap
    row.values = {{"paradigm", r.paradigm},
                  {"seed", std::to_string(r.seed)},
                  {"config_hash", r.config_hash},
                  {"status", "missing"},
                  {"failure_reason", "no result: the run's process or task died, was cancelled or never ran"}};
  } else {
    row.values = sim::ParseFlatJson(sim::ReadTextFile(dir + "/metrics.json"));
  }
  row.values["run_id"] = r.id;
  row.values["variant"] = r.variant;
  row.run_id = r.id;
  row.variant = r.variant;
  row.scenario = r.scenario;
  row.paradigm = r.paradigm;
  row.seed = r.seed;
  return row;
}

// one wall_clock.csv line: the run's wall-clock metrics and its process.json
std::string WallClockLine(const std::string& dir, const SummaryRow& row) {
  std::map<std::string, std::string> proc;
  if (fs::exists(dir + "/process.json")) proc = sim::ParseFlatJson(sim::ReadTextFile(dir + "/process.json"));
  std::map<std::string, std::string> v = row.values;
  return CsvField(row.run_id) + "," + v["wall_time_s"] + "," + v["real_time_factor"] + "," +
         proc["process_wall_s"] + "," + proc["peak_rss_mb"] + "\n";
}

}  // namespace

std::vector<SummaryRow> WriteSummary(const std::string& out_dir, const std::vector<PlannedRun>& runs) {
  const std::vector<std::string> columns = SummaryColumns();
  std::string csv;
  for (std::size_t i = 0; i < columns.size(); ++i) csv += (i ? "," : "") + columns[i];
  csv += "\n";
  std::string wall = "run_id,wall_time_s,real_time_factor,process_wall_s,peak_rss_mb\n";
  std::vector<SummaryRow> rows;
  for (const PlannedRun& r : runs) {
    const std::string dir = out_dir + "/runs/" + r.id;
    const bool missing = !fs::exists(dir + "/metrics.json");
    rows.push_back(RowOfRun(dir, r, missing));
    const SummaryRow& row = rows.back();
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const auto it = row.values.find(columns[i]);
      csv += (i ? "," : "") + CsvField(it == row.values.end() ? std::string() : it->second);
    }
    csv += "\n";
    if (!missing) wall += WallClockLine(dir, row);
  }
  sim::WriteFileAtomic(out_dir + "/summary.csv", csv);
  sim::WriteFileAtomic(out_dir + "/wall_clock.csv", wall);
  return rows;
}

namespace {

// the means of one scenario x variant x paradigm over its runs that did not fail
struct TableGroup {
  std::string scenario, variant, paradigm;
  int runs = 0, failed = 0, ok = 0;
  double collisions = 0, moving = 0, crashes = 0, speed = 0, goals = 0;
  std::vector<double> causes = std::vector<double>(sim::CollisionCauses().size(), 0.0);
  double hover = 0, precision = 0, recall = 0;
};

std::vector<TableGroup> TableGroups(const std::vector<SummaryRow>& rows) {
  std::vector<TableGroup> groups;
  for (const RowGroup& rg : GroupRows(rows)) {
    TableGroup g{rg.scenario, rg.variant, rg.paradigm};
    for (const SummaryRow* r : rg.rows) {
      ++g.runs;
      if (r->Failed()) {
        ++g.failed;
        continue;
      }
      ++g.ok;
      g.collisions += r->Number("collisions");
      g.moving += r->Number("collisions_moving");
      g.crashes += r->Number("crashes");
      g.speed += r->Number("mean_speed_mps");
      g.goals += r->Number("goals_reached");
      for (size_t c = 0; c < sim::CollisionCauses().size(); ++c)
        g.causes[c] += r->Number("collisions_" + sim::CollisionCauses()[c]);
      g.hover += r->Number("hover_fraction");
      g.precision += r->Number("map_precision");
      g.recall += r->Number("map_recall");
    }
    groups.push_back(g);
  }
  return groups;
}

// the variant column: its header and cells padded to `width` (empty when hidden)
struct VariantColumn {
  bool shown = false;
  std::size_t width = 7;
  [[nodiscard]] std::string Header() const { return shown ? "variant" + std::string(width - 7 + 1, ' ') : ""; }
  [[nodiscard]] std::string Cell(const std::string& v) const {
    return shown ? v + std::string(width - v.size() + 1, ' ') : "";
  }
};

// collisions, crashes, speed and goals per group
void PrintMeansTable(const std::vector<TableGroup>& groups, const VariantColumn& vc, std::ostream& os) {
  char line[512];
  std::snprintf(line, sizeof(line), "%-10s %s%-18s %5s %6s %10s %7s %7s %10s %6s\n", "scenario",
                vc.Header().c_str(), "paradigm", "runs", "failed", "collisions", "moving", "crashes", "speed m/s",
                "goals");
  os << line;
  for (const TableGroup& g : groups) {
    const double n = g.ok;
    const std::string v = vc.Cell(g.variant);
    if (g.ok == 0) {
      std::snprintf(line, sizeof(line), "%-10s %s%-18s %5d %6d %10s %7s %7s %10s %6s\n", g.scenario.c_str(),
                    v.c_str(), g.paradigm.c_str(), g.runs, g.failed, "-", "-", "-", "-", "-");
      os << line;
      continue;
    }
    std::snprintf(line, sizeof(line), "%-10s %s%-18s %5d %6d %10.2f %7.2f %7.2f %10.2f %6.1f\n",
                  g.scenario.c_str(), v.c_str(), g.paradigm.c_str(), g.runs, g.failed,
                  g.collisions / n, g.moving / n, g.crashes / n, g.speed / n, g.goals / n);
    os << line;
  }
}

// the collisions by cause (results/README.md), hovering and the map's quality per group
void PrintCausesTable(const std::vector<TableGroup>& groups, const VariantColumn& vc, std::ostream& os) {
  char line[512];
  std::snprintf(line, sizeof(line), "\n%-10s %s%-18s %6s %7s %7s %9s %8s %7s %6s %6s\n", "scenario",
                vc.Header().c_str(), "paradigm", "hover", "unseen", "mapped", "untracked", "tracked", "hover%",
                "map P", "map R");
  os << line;
  for (const TableGroup& g : groups) {
    if (g.ok == 0) continue;
    const double n = g.ok;
    const std::string v = vc.Cell(g.variant);
    std::snprintf(line, sizeof(line), "%-10s %s%-18s %6.2f %7.2f %7.2f %9.2f %8.2f %7.1f %6.3f %6.3f\n",
                  g.scenario.c_str(), v.c_str(), g.paradigm.c_str(), g.causes[0] / n, g.causes[1] / n,
                  g.causes[2] / n, g.causes[3] / n, g.causes[4] / n, 100.0 * g.hover / n, g.precision / n,
                  g.recall / n);
    os << line;
  }
}

}  // namespace

void PrintSweepTable(const std::vector<SummaryRow>& rows, std::ostream& os) {
  const std::vector<TableGroup> groups = TableGroups(rows);
  std::set<std::string> variants;
  VariantColumn vc;
  for (const TableGroup& g : groups) {
    variants.insert(g.variant);
    vc.width = std::max(vc.width, g.variant.size());
  }
  vc.shown = variants.size() > 1;
  PrintMeansTable(groups, vc, os);
  PrintCausesTable(groups, vc, os);
  os << "(means per run over runs that did not fail; causes: hover, unseen_static, mapped_static,\n"
        " untracked_pedestrian, tracked_pedestrian; map P/R: map_precision, map_recall)\n";
  // runs with warnings (a module switched off, a stream stopped): metrics.json says which
  std::vector<std::string> warned;
  for (const SummaryRow& r : rows) {
    const double w = r.Number("warnings");
    if (w > 0) warned.push_back(r.run_id + " (" + std::to_string(static_cast<long long>(w)) + ")");
  }
  if (!warned.empty()) {
    os << warned.size() << " run" << (warned.size() > 1 ? "s" : "") << " with warnings (runs/<run>/metrics.json, "
       << "warning_messages):";
    for (std::size_t i = 0; i < warned.size() && i < 10; ++i) os << " " << warned[i];
    if (warned.size() > 10) os << " and " << warned.size() - 10 << " more";
    os << "\n";
  }
}

}  // namespace asaa::tools
