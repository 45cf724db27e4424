#include "tools/report/report.hpp"

#include "core/hash.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "sim/io/file.hpp"
#include "sim/io/json.hpp"
#include "sim/io/process.hpp"
#include "sim/meters/metrics.hpp"
#include "tools/report/claims.hpp"
#include "tools/experiment/csv.hpp"
#include "tools/report/report_html.hpp"

#ifndef ASAA_SOURCE_DIR
#define ASAA_SOURCE_DIR ""
#endif

namespace asaa::tools {

namespace fs = std::filesystem;

namespace {

std::string FixedImpl(double v, int digits) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  std::string s = buf;
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s = s.substr(1);  // no "-0.00"
  return s;
}

std::vector<double> Column(const std::vector<const SummaryRow*>& rows, const std::string& col) {
  std::vector<double> v;
  for (const SummaryRow* r : rows) {
    const double x = r->Number(col);
    if (!std::isnan(x)) v.push_back(x);  // an empty cell: no value (e.g. no pedestrians)
  }
  return v;
}

std::string CellKey(const ReportGroup& g, const std::string& metric) {
  return g.scenario + "/" + g.variant + "/" + g.paradigm + "/" + metric;
}

/// Paired columns of two groups: the seeds where both ran without failing.
void Pair(const ReportGroup& a, const ReportGroup& ref, const std::string& col, std::vector<double>* va,
          std::vector<double>* vr) {
  std::map<int, double> r;
  for (const SummaryRow* x : ref.Ok()) r[x->seed] = x->Number(col);
  for (const SummaryRow* x : a.Ok()) {
    const auto it = r.find(x->seed);
    if (it == r.end()) continue;
    va->push_back(x->Number(col));
    vr->push_back(it->second);
  }
}

double Total(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) {
    if (std::isfinite(x)) s += x;
  }
  return s;
}

}  // namespace

BootstrapOptions CellOptions(const BootstrapOptions& base, const std::string& key) {
  const std::uint64_t h = core::Fnv1a64(key);
  BootstrapOptions o = base;
  o.seed = base.seed ^ h;
  return o;
}


std::vector<ReportGroup> GroupReportRows(const std::vector<SummaryRow>& rows) {
  std::vector<ReportGroup> groups;
  for (const RowGroup& g : GroupRows(rows)) groups.push_back(ReportGroup{g.scenario, g.variant, g.paradigm, g.rows});
  return groups;
}

std::vector<const SummaryRow*> ReportGroup::Ok() const {
  std::vector<const SummaryRow*> ok;
  for (const SummaryRow* r : rows) {
    if (!r->Failed()) ok.push_back(r);
  }
  return ok;
}

int ReportGroup::FailedCount() const { return static_cast<int>(rows.size() - Ok().size()); }

std::string Fixed(double v, int digits) { return FixedImpl(v, digits); }

std::string Percent(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%+.0f%%", 100.0 * v);
  std::string s = buf;
  if (s == "-0%" || s == "+0%") s = "0%";
  return s;
}


std::string FormatInterval(const Interval& iv, int digits) {
  if (!iv.defined) return "n/a";
  return Fixed(iv.estimate, digits) + " [" + Fixed(iv.lo, digits) + ", " + Fixed(iv.hi, digits) + "]";
}

std::string FormatChange(const Interval& iv) {
  if (!iv.defined) return iv.n == 0 ? "n/a (no pairs)" : "n/a (reference total 0)";
  return Percent(iv.estimate) + " [" + Percent(iv.lo) + ", " + Percent(iv.hi) + "]";
}

Interval GroupMean(const ReportGroup& g, const std::string& column, const BootstrapOptions& options) {
  return BootstrapMean(Column(g.Ok(), column), CellOptions(options, CellKey(g, column)));
}

Interval GroupChange(const ReportGroup& g, const ReportGroup& ref, const std::string& column,
                     const BootstrapOptions& options) {
  std::vector<double> a, r;
  Pair(g, ref, column, &a, &r);
  return PairedRelativeChange(a, r, CellOptions(options, CellKey(g, column) + "/paired"));
}

double GroupTotal(const ReportGroup& g, const std::string& column) { return Total(Column(g.Ok(), column)); }

const std::vector<ReportMetric>& ReportMetrics() {
  static const std::vector<ReportMetric> m = {
      {"collisions", "collisions", true, true},
      {"collisions_moving", "collisions while moving", true, true},
      {"crashes", "crashes", true, true},
      {"mean_speed_mps", "mean speed (m/s)", false, true},
      {"goals_reached", "goals reached", true, false},
      {"min_clearance_pedestrian_m", "min clearance to pedestrians (m)", false, false},
      {"min_clearance_static_m", "min clearance to static (m)", false, false},
      {"hover_fraction", "hovering (fraction of time)", false, false},
      {"pedestrian_fov_fraction", "pedestrians in FOV (fraction)", false, false},
      {"flight_dir_fov_fraction", "flight direction in FOV (fraction)", false, false},
      {"distance_m", "distance (m)", false, false},
      {"sim_time_s", "sim time (s)", false, false},
  };
  return m;
}

std::string ReportMarkdown(const std::vector<SummaryRow>& rows, const ReportOptions& options,
                           const std::vector<std::string>& figures, const std::vector<std::string>& media,
                           const std::string& wall_clock_csv) {
  std::ostringstream md;
  const std::vector<ReportGroup> groups = GroupReportRows(rows);
  int failed = 0, missing = 0;
  for (const SummaryRow& r : rows) failed += r.Failed() ? 1 : 0;
  for (const SummaryRow& r : rows) missing += r.Missing() ? 1 : 0;
  const BootstrapOptions& bo = options.bootstrap;
  md << "# Sweep report\n\n";
  md << rows.size() << " runs, " << failed << " failed";
  if (missing > 0) md << " (" << missing << " of them missing: planned, with no result)";
  md << ". Each cell: the mean per run over the runs "
     << "that did not fail, with its " << Fixed(100.0 * bo.level, 0)
     << "% percentile bootstrap interval over runs (" << bo.resamples << " resamples, seed " << bo.seed
     << "); event counts also give the total in parentheses. Made by `asaa report` from summary.csv.\n";

  // scenario x variant sections, in first-appearance order
  std::vector<std::pair<std::string, std::string>> sections;
  std::set<std::string> variants;
  for (const ReportGroup& g : groups) {
    variants.insert(g.variant);
    const auto key = std::make_pair(g.scenario, g.variant);
    if (std::find(sections.begin(), sections.end(), key) == sections.end()) sections.push_back(key);
  }
  const bool show_variant = variants.size() > 1;
  const auto& metrics = ReportMetrics();
  for (const auto& [scenario, variant] : sections) {
    md << "\n## " << scenario;
    if (show_variant) md << ", variant `" << variant << "`";
    md << "\n\n";
    std::vector<const ReportGroup*> sg;
    for (const ReportGroup& g : groups) {
      if (g.scenario == scenario && g.variant == variant) sg.push_back(&g);
    }
    // main table: the paper's metrics; then the others
    for (int part = 0; part < 2; ++part) {
      std::vector<const ReportMetric*> cols;
      for (const ReportMetric& m : metrics) {
        const bool main = m.paired || m.column == "goals_reached";
        if ((part == 0) == main) cols.push_back(&m);
      }
      md << "| paradigm | runs | failed |";
      for (const ReportMetric* m : cols) md << " " << m->label << " |";
      md << "\n|---|---:|---:|";
      for (std::size_t i = 0; i < cols.size(); ++i) md << "---:|";
      md << "\n";
      for (const ReportGroup* g : sg) {
        const auto ok = g->Ok();
        md << "| " << g->paradigm << " | " << g->rows.size() << " | " << g->FailedCount() << " |";
        for (const ReportMetric* m : cols) {
          const std::vector<double> v = Column(ok, m->column);
          const Interval iv = BootstrapMean(v, CellOptions(bo, CellKey(*g, m->column)));
          md << " " << FormatInterval(iv, 2);
          if (m->count && iv.defined) md << " (" << Fixed(Total(v), 0) << ")";
          md << " |";
        }
        md << "\n";
      }
      md << "\n";
    }
    // paired changes against the reference paradigm
    const auto ref = std::find_if(sg.begin(), sg.end(),
                                  [&](const ReportGroup* g) { return g->paradigm == options.reference_paradigm; });
    if (ref == sg.end()) {
      md << "No `" << options.reference_paradigm << "` runs here: no paired changes.\n";
      continue;
    }
    md << "Change against `" << options.reference_paradigm
       << "` on the same seeds (sum over the paired seeds / the reference's sum - 1; interval by a paired "
       << "bootstrap over seeds):\n\n";
    std::vector<const ReportMetric*> cols;
    for (const ReportMetric& m : metrics) {
      if (m.paired) cols.push_back(&m);
    }
    md << "| paradigm | pairs |";
    for (const ReportMetric* m : cols) md << " " << m->label << " |";
    md << "\n|---|---:|";
    for (std::size_t i = 0; i < cols.size(); ++i) md << "---:|";
    md << "\n";
    for (const ReportGroup* g : sg) {
      if (g == *ref) continue;
      int pairs = 0;
      std::string cells;
      for (const ReportMetric* m : cols) {
        std::vector<double> a, r;
        Pair(*g, **ref, m->column, &a, &r);
        const Interval iv = PairedRelativeChange(a, r, CellOptions(bo, CellKey(*g, m->column) + "/paired"));
        pairs = std::max(pairs, iv.n);
        cells += " " + FormatChange(iv) + " |";
      }
      md << "| " << g->paradigm << " | " << pairs << " |" << cells << "\n";
    }
  }

  md << "\n## Why the robot hovers, and what fills its map\n\n" << HoverMarkdown(rows);

  md << "\n## The paper's claims beside ours\n\n" << ClaimsMarkdown(rows, options);

  // every variant's asaa against the reference, one row each (the forest plot's numbers)
  const std::vector<ForestRow> forest = SensitivityForest(rows, options);
  if (show_variant && !forest.empty()) {
    md << "\n## Collisions while moving, `asaa` against `" << options.reference_paradigm << "`, per variant\n\n"
       << "Paired relative change on the same seeds with its 95% bootstrap interval and the exact paired "
       << "sign-flip test (figures/forest.png draws it).\n\n| scenario | variant | pairs | change | sign-flip p | paper |\n"
       << "|---|---|---:|---:|---:|---:|\n";
    for (const ForestRow& f : forest) {
      md << "| " << f.scenario << " | " << f.variant << " | " << f.change.n << " | " << FormatChange(f.change) << " | "
         << Fixed(f.test.p, 3) << (f.test.exact ? "" : " (MC)") << " | " << Percent(f.paper_change) << " |\n";
    }
  }

  // failed runs
  bool any_failed = false;
  for (const SummaryRow& r : rows) {
    if (!r.Failed()) continue;
    if (!any_failed) md << "\n## Failed runs\n\n";
    any_failed = true;
    const auto it = r.values.find("failure_reason");
    md << "- `" << r.run_id << "`: " << (it == r.values.end() ? "" : it->second) << "\n";
  }

  if (!figures.empty()) {
    md << "\n## Figures\n\n";
    for (const std::string& f : figures) md << "![" << fs::path(f).stem().string() << "](" << f << ")\n\n";
  }
  // hook: videos (runs/<id>/video.mp4) and stills (runs/<id>/*.png) when runs made them
  if (!media.empty()) {
    md << "\n## Videos and stills\n\n";
    for (const std::string& m : media) md << "- [" << m << "](" << m << ")\n";
  }

  // wall clock (not reproducible, so last and optional)
  if (!wall_clock_csv.empty()) {
    const auto table = ParseCsv(wall_clock_csv);
    double wall = 0.0, peak = 0.0, rtf_sum = 0.0;
    int n = 0, rtf_n = 0;
    for (std::size_t i = 1; i < table.size(); ++i) {
      if (table[i].size() < 5) continue;
      ++n;
      wall += std::atof(table[i][3].c_str());
      peak = std::max(peak, std::atof(table[i][4].c_str()));
      const double rtf = std::atof(table[i][2].c_str());
      if (rtf > 0.0) {
        rtf_sum += rtf;
        ++rtf_n;
      }
    }
    if (n > 0) {
      md << "\n## Compute\n\n" << n << " runs, " << Fixed(wall, 0) << " s of run time in total (summed over "
         << "processes), mean real-time factor " << Fixed(rtf_n ? rtf_sum / rtf_n : NAN, 1)
         << "x, peak memory of a run " << Fixed(peak, 0) << " MB (from wall_clock.csv).\n";
    }
  }
  return md.str();
}

std::string FigureStatsCsv(const std::vector<SummaryRow>& rows, const BootstrapOptions& options) {
  std::string csv = "scenario,variant,paradigm,metric,label,mean,lo,hi,n\n";
  for (const ReportGroup& g : GroupReportRows(rows)) {
    const auto ok = g.Ok();
    for (const ReportMetric& m : ReportMetrics()) {
      if (!m.paired) continue;
      const Interval iv = BootstrapMean(Column(ok, m.column), CellOptions(options, CellKey(g, m.column)));
      csv += CsvField(g.scenario) + "," + CsvField(g.variant) + "," + g.paradigm + "," + m.column + "," +
             CsvField(m.label) + "," + (iv.defined ? sim::FormatDouble(iv.estimate) : "") + "," +
             (iv.defined ? sim::FormatDouble(iv.lo) : "") + "," + (iv.defined ? sim::FormatDouble(iv.hi) : "") +
             "," + std::to_string(iv.n) + "\n";
    }
  }
  return csv;
}

std::string FindFiguresScript() {
  std::vector<fs::path> candidates;
  if (std::string(ASAA_SOURCE_DIR).size() > 0) {
    candidates.push_back(fs::path(ASAA_SOURCE_DIR) / "tools" / "report" / "report_figures.py");
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "tools" / "report" / "report_figures.py");
  for (const fs::path& p : candidates) {
    if (fs::exists(p)) return p.string();
  }
  return "";
}

std::string FigureCausesCsv(const std::vector<SummaryRow>& rows) {
  std::string csv = "scenario,variant,paradigm,cause,total,runs\n";
  for (const ReportGroup& g : GroupReportRows(rows)) {
    const int runs = static_cast<int>(g.Ok().size());
    for (const std::string& c : sim::CollisionCauses()) {
      csv += CsvField(g.scenario) + "," + CsvField(g.variant) + "," + g.paradigm + "," + c + "," +
             sim::FormatDouble(GroupTotal(g, "collisions_" + c)) + "," + std::to_string(runs) + "\n";
    }
  }
  return csv;
}

std::vector<SummaryRow> WithSharedRuns(const std::vector<SummaryRow>& rows,
                                       const std::vector<ExperimentVariant>& variants) {
  std::vector<SummaryRow> out = rows;
  for (const ExperimentVariant& v : variants) {
    if (v.share_from.empty()) continue;
    for (const SummaryRow& r : rows) {
      if (r.variant != v.share_from ||
          std::find(v.paradigms.begin(), v.paradigms.end(), r.paradigm) != v.paradigms.end())
        continue;
      SummaryRow copy = r;
      copy.variant = v.name;
      out.push_back(std::move(copy));
    }
  }
  return out;
}

std::vector<SummaryRow> ReadReportRows(const std::string& dir) {
  const std::vector<SummaryRow> rows = ReadSummary(dir + "/summary.csv");
  const std::string experiment = dir + "/experiment.yaml";
  if (!fs::exists(experiment)) return rows;
  const ExperimentConfig e = config::LoadYamlFile<ExperimentConfig>(experiment);
  return WithSharedRuns(rows, e.variants);
}

namespace {
// per variant, the claims' results
std::vector<std::pair<std::string, std::vector<ClaimResult>>> ClaimsPerVariant(const std::vector<SummaryRow>& rows,
                                                                               const ReportOptions& options) {
  std::vector<std::pair<std::string, std::vector<ClaimResult>>> out;
  for (const std::string& v : ClaimVariants(rows)) out.push_back({v, EvaluateClaims(rows, options.bootstrap, v)});
  return out;
}
}  // namespace

std::string ClaimsSentence(const std::vector<SummaryRow>& rows, const ReportOptions& options) {
  std::string s;
  for (const auto& [variant, results] : ClaimsPerVariant(rows, options)) {
    std::map<std::string, std::vector<std::string>> by;
    for (const ClaimResult& c : results) by[c.verdict].push_back(c.claim->id);
    std::string part = "`" + variant + "` reproduces " + std::to_string(by["reproduced"].size()) + " of " +
                       std::to_string(results.size());
    for (const char* k : {"reproduced", "opposite", "not reproduced"}) {
      if (by[k].empty()) continue;
      std::string ids;
      for (const std::string& id : by[k]) ids += (ids.empty() ? "" : ", ") + id;
      part += std::string("; ") + k + ": " + ids;
    }
    part += "; " + std::to_string(by["not enough runs to tell"].size()) + " not enough runs to tell";
    s += (s.empty() ? "" : ". ") + part;
  }
  return s.empty() ? "No runs." : "Which variant reproduces what: " + s + ".";
}

std::string ClaimsMarkdown(const std::vector<SummaryRow>& rows, const ReportOptions& options) {
  const auto per = ClaimsPerVariant(rows, options);
  std::ostringstream md;
  md << ClaimsSentence(rows, options) << "\n\n| claim | paper |";
  for (const auto& [variant, results] : per) md << " `" << variant << "` ours | verdict |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < per.size(); ++i) md << "---|---|";
  md << "\n";
  for (std::size_t k = 0; k < PaperClaims().size(); ++k) {
    md << "| " << PaperClaims()[k].text << " | " << PaperClaims()[k].paper << " |";
    for (const auto& [variant, results] : per) md << " " << results[k].ours << " | **" << results[k].verdict << "** |";
    md << "\n";
  }
  md << "\nA verdict other than *not enough runs to tell* needs " << kClaimMinRuns
     << " paired seeds or more; *reproduced* and *opposite* also need the exact paired sign-flip test to reject "
     << "\"no difference\" at p < " << Fixed(kClaimAlpha, 2) << " (results/README.md).\n";
  return md.str();
}

namespace {
// the columns of the hover and map-content table: (summary.csv column, label)
const std::vector<std::pair<std::string, std::string>>& HoverColumns() {
  static const std::vector<std::pair<std::string, std::string>> cols = {
      {"hover_fraction", "no path"},
      {"no_path_static_fraction", "static"},
      {"no_path_dynamic_fraction", "dynamic"},
      {"no_path_unseen_fraction", "unseen"},
      {"no_path_at_start_fraction", "at start"},
      {"no_path_near_static_fraction", "within D_min"},
      {"no_path_near_walker_fraction", "walker < 1.5 m"},
      {"no_path_elsewhere_fraction", "elsewhere"},
      {"map_precision", "precision"},
      {"map_false_pedestrian", "walker residue"},
      {"map_false_near_static", "near static"},
      {"map_false_floating", "floating"},
  };
  return cols;
}
}  // namespace

std::string HoverMarkdown(const std::vector<SummaryRow>& rows) {
  std::ostringstream md;
  md << "Shares of the sim time without a path, by the reason that rejected the most candidates (static, "
        "dynamic, unseen; outside, infeasible and altitude are in metrics.json) and by where the robot was; and "
        "the map's occupied voxels: true (precision) or false, by what they are (results/README.md). Means over "
        "the runs that did not fail.\n\n| scenario | variant | paradigm |";
  for (const auto& c : HoverColumns()) md << " " << c.second << " |";
  md << "\n|---|---|---|";
  for (std::size_t i = 0; i < HoverColumns().size(); ++i) md << "---:|";
  md << "\n";
  for (const ReportGroup& g : GroupReportRows(rows)) {
    md << "| " << g.scenario << " | " << g.variant << " | " << g.paradigm << " |";
    const auto ok = g.Ok();
    for (const auto& c : HoverColumns()) {
      const std::vector<double> v = Column(ok, c.first);
      md << " " << (v.empty() ? "n/a" : Fixed(Total(v) / static_cast<double>(v.size()), 2)) << " |";
    }
    md << "\n";
  }
  return md.str();
}

std::string HoverCsv(const std::vector<SummaryRow>& rows) {
  std::string csv = "scenario,variant,paradigm,column,mean,runs\n";
  for (const ReportGroup& g : GroupReportRows(rows)) {
    const auto ok = g.Ok();
    for (const auto& c : HoverColumns()) {
      const std::vector<double> v = Column(ok, c.first);
      csv += CsvField(g.scenario) + "," + CsvField(g.variant) + "," + g.paradigm + "," + c.first + "," +
             (v.empty() ? std::string() : sim::FormatDouble(Total(v) / static_cast<double>(v.size()))) + "," +
             std::to_string(v.size()) + "\n";
    }
  }
  return csv;
}

std::vector<ForestRow> SensitivityForest(const std::vector<SummaryRow>& rows, const ReportOptions& options) {
  const std::vector<ReportGroup> groups = GroupReportRows(rows);
  std::vector<ForestRow> out;
  for (const ReportGroup& g : groups) {
    if (g.paradigm != "asaa") continue;
    const auto ref = std::find_if(groups.begin(), groups.end(), [&](const ReportGroup& r) {
      return r.scenario == g.scenario && r.variant == g.variant && r.paradigm == options.reference_paradigm;
    });
    if (ref == groups.end()) continue;
    ForestRow f;
    f.scenario = g.scenario;
    f.variant = g.variant;
    std::vector<double> a, b;
    Pair(g, *ref, "collisions_moving", &a, &b);
    const BootstrapOptions cell = CellOptions(options.bootstrap, CellKey(g, "collisions_moving") + "/paired");
    f.change = PairedRelativeChange(a, b, cell);
    f.test = SignFlipTest(a, b, cell.seed);
    // the paper's figure for this scenario's task type
    f.paper_change = std::nan("");
    std::string type = g.scenario;
    if (!g.rows.empty() && g.rows.front()->values.count("scenario")) type = g.rows.front()->values.at("scenario");
    for (const PaperClaim& c : PaperClaims()) {
      if (c.metric == "collisions_moving" && c.pairs.size() == 1 && c.pairs[0].first == "asaa" &&
          std::find(c.scenarios.begin(), c.scenarios.end(), type) != c.scenarios.end())
        f.paper_change = c.paper_change;
    }
    out.push_back(f);
  }
  return out;
}

std::string ForestCsv(const std::vector<ForestRow>& forest) {
  std::string csv = "scenario,variant,change,lo,hi,n,p,paper\n";
  auto num = [](double v) { return std::isfinite(v) ? sim::FormatDouble(v) : std::string(); };
  for (const ForestRow& f : forest) {
    const bool d = f.change.defined;
    csv += CsvField(f.scenario) + "," + CsvField(f.variant) + "," + (d ? num(f.change.estimate) : "") + "," +
           (d ? num(f.change.lo) : "") + "," + (d ? num(f.change.hi) : "") + "," + std::to_string(f.change.n) + "," +
           num(f.test.p) + "," + num(f.paper_change) + "\n";
  }
  return csv;
}

std::string WriteReport(const std::string& dir, const ReportOptions& options, std::ostream& log) {
  const std::vector<SummaryRow> rows = ReadReportRows(dir);
  std::vector<std::string> figures;
  std::string figures_note = options.figures ? "" : "asaa report --no-figures";
  if (options.figures) {
    fs::create_directories(dir + "/figures");
    sim::WriteFileAtomic(dir + "/figures/stats.csv", FigureStatsCsv(rows, options.bootstrap));
    sim::WriteFileAtomic(dir + "/figures/causes.csv", FigureCausesCsv(rows));
    sim::WriteFileAtomic(dir + "/figures/forest.csv", ForestCsv(SensitivityForest(rows, options)));
    sim::WriteFileAtomic(dir + "/figures/hover.csv", HoverCsv(rows));
    const std::string script = options.figures_script.empty() ? FindFiguresScript() : options.figures_script;
    if (script.empty()) {
      figures_note = "tools/report/report_figures.py not found";
      log << "report: tools/report/report_figures.py not found: no figures\n";
    } else {
      // Debian's python3 first (python3-matplotlib belongs to it), then python3 on PATH
      const bool debian = fs::exists("/usr/bin/python3");
      int rc = sim::RunProgram({debian ? "/usr/bin/python3" : "python3", script, dir});
      if (debian && (rc == 3 || rc == 127)) rc = sim::RunProgram({"python3", script, dir});
      if (rc == 127) {
        figures_note = "python3 is not installed (apt-get install python3-matplotlib)";
      } else if (rc == 3) {
        figures_note = "python3-matplotlib is not installed (apt-get install python3-matplotlib)";
      } else if (rc != 0) {
        figures_note = script + " failed (exit " + std::to_string(rc) + ")";
      }
      if (!figures_note.empty()) log << "report: " << figures_note << ": no figures\n";
    }
    std::vector<std::string> pngs;
    if (fs::exists(dir + "/figures")) {
      for (const auto& e : fs::directory_iterator(dir + "/figures")) {
        if (e.path().extension() == ".png") pngs.push_back("figures/" + e.path().filename().string());
      }
    }
    std::sort(pngs.begin(), pngs.end());
    figures = pngs;
  }
  std::vector<std::string> media;
  for (const SummaryRow& r : rows) {
    const fs::path run = fs::path(dir) / "runs" / r.run_id;
    if (!fs::exists(run)) continue;
    std::vector<std::string> here;
    for (const auto& e : fs::directory_iterator(run)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".mp4" || ext == ".png") here.push_back("runs/" + r.run_id + "/" + e.path().filename().string());
    }
    std::sort(here.begin(), here.end());
    media.insert(media.end(), here.begin(), here.end());
  }
  std::string wall;
  if (fs::exists(dir + "/wall_clock.csv")) wall = sim::ReadTextFile(dir + "/wall_clock.csv");
  const std::string path = dir + "/summary.md";
  sim::WriteFileAtomic(path, ReportMarkdown(rows, options, figures, media, wall));
  return WriteReportHtml(dir, options, figures, figures_note);
}

void Report(const std::string& dir, const ReportOptions& options, std::ostream& os, std::ostream& log) {
  const std::string path = WriteReport(dir, options, log);
  // the claims' verdicts per variant, then the page's path (the last line)
  os << "The paper's claims beside ours (" << dir << "/summary.md):\n\n"
     << ClaimsMarkdown(ReadReportRows(dir), options) << "\n"
     << path << "\n";
}

}  // namespace asaa::tools
