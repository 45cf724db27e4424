#include "tools/report/report_html.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "scenarios/episode.hpp"
#include "sim/io/file.hpp"
#include "sim/io/json.hpp"
#include "sim/meters/metrics.hpp"
#include "tools/report/claims.hpp"
#include "tools/experiment/csv.hpp"
#include "tools/experiment/sweep.hpp"

namespace asaa::tools {

namespace fs = std::filesystem;

namespace {

// the page's style and script, inline (no network, no library)
const char* kCss = R"(body{font:15px/1.45 system-ui,sans-serif;margin:0 auto;max-width:1280px;padding:0 18px 40px;color:#222}
h1{font-size:26px;margin:18px 0 4px}h2{font-size:20px;border-bottom:2px solid #ddd;padding-bottom:3px;margin-top:34px}
h3{font-size:16px;margin:18px 0 6px}table{border-collapse:collapse;margin:6px 0 12px;font-size:13.5px}
th,td{border:1px solid #ccc;padding:3px 7px;text-align:left;vertical-align:top}th{background:#f2f2f2}
td.n{text-align:right;font-variant-numeric:tabular-nums}table.sortable th{cursor:pointer;user-select:none}
table.sortable th:after{content:" \2195";color:#999}table.sortable th.asc:after{content:" \2191";color:#000}
table.sortable th.desc:after{content:" \2193";color:#000}tr.failed td{background:#fde8e8}
.verdict{font-weight:600;padding:1px 6px;border-radius:3px;white-space:nowrap}
.v-reproduced{background:#d8f3dc;color:#1b5e20}.v-not-reproduced{background:#ffe0b2;color:#8a4b00}
.v-opposite{background:#ffcdd2;color:#a00}.v-not-enough-runs-to-tell{background:#e8e8e8;color:#444}
figure{display:inline-block;margin:8px 12px 8px 0}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:13px;color:#555}.note{color:#555;font-size:13.5px}nav a{margin-right:12px}
#generated{color:#777;font-size:13px;margin:0}.filters{margin:6px 0}.filters input,.filters select{margin-right:10px}
#collision-table td,#run-table td{white-space:nowrap})";

const char* kScript = R"(document.querySelectorAll('table.sortable').forEach(function(t){
  t.querySelectorAll('thead th').forEach(function(th,i){th.addEventListener('click',function(){
    var asc=!th.classList.contains('asc');
    t.querySelectorAll('thead th').forEach(function(h){h.classList.remove('asc','desc');});
    th.classList.add(asc?'asc':'desc');
    var b=t.tBodies[0],rows=Array.prototype.slice.call(b.rows);
    function key(r){var c=r.cells[i];return c.hasAttribute('data-v')?c.getAttribute('data-v'):c.textContent;}
    rows.sort(function(x,y){var a=key(x),c=key(y),na=parseFloat(a),nc=parseFloat(c);
      var d=(!isNaN(na)&&!isNaN(nc))?na-nc:a.localeCompare(c);return asc?d:-d;});
    rows.forEach(function(r){b.appendChild(r);});});});});
function filterCollisions(){
  var q=document.getElementById('collision-filter').value.toLowerCase();
  var cause=document.getElementById('collision-cause').value;
  var shown=0;
  document.querySelectorAll('#collision-table tbody tr').forEach(function(r){
    var ok=r.textContent.toLowerCase().indexOf(q)>=0&&(cause===''||r.getAttribute('data-cause')===cause);
    r.style.display=ok?'':'none';if(ok)shown++;});
  document.getElementById('collision-count').textContent=shown;}
var cf=document.getElementById('collision-filter');
if(cf){cf.addEventListener('input',filterCollisions);
  document.getElementById('collision-cause').addEventListener('change',filterCollisions);})";

std::string Slug(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
  return out;
}

// a table cell; numeric cells carry their value for sorting
std::string Td(const std::string& text) { return "<td>" + HtmlEscape(text) + "</td>"; }
std::string TdNum(const std::string& text, double v) {
  return "<td class=\"n\" data-v=\"" + (std::isfinite(v) ? sim::FormatDouble(v) : std::string("")) + "\">" +
         HtmlEscape(text) + "</td>";
}

std::string Value(const SummaryRow& r, const std::string& key) {
  const auto it = r.values.find(key);
  return it == r.values.end() ? std::string() : it->second;
}

std::string Get(const std::map<std::string, std::string>& m, const std::string& key,
                const std::string& fallback = "not recorded") {
  const auto it = m.find(key);
  return it == m.end() || it->second.empty() ? fallback : it->second;
}

// "description: ..." of experiment.yaml, unquoted
std::string Description(const std::string& yaml) {
  std::istringstream in(yaml);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("description:", 0) != 0) continue;
    std::string v = line.substr(12);
    v.erase(0, v.find_first_not_of(' '));
    if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front()) v = v.substr(1, v.size() - 2);
    return v;
  }
  return "";
}

// the sections of the headline and ablation tables: scenario x variant, first-appearance order
std::vector<std::pair<std::string, std::string>> Sections(const std::vector<ReportGroup>& groups) {
  std::vector<std::pair<std::string, std::string>> s;
  for (const ReportGroup& g : groups) {
    const auto key = std::make_pair(g.scenario, g.variant);
    if (std::find(s.begin(), s.end(), key) == s.end()) s.push_back(key);
  }
  return s;
}

void ExperimentSection(const HtmlReportInputs& in, std::ostream& h) {
  std::set<std::string> versions, hashes, variants, paradigms;
  std::vector<std::string> scenario_order;
  std::map<std::string, std::set<int>> seeds;
  int failed = 0;
  for (const SummaryRow& r : in.rows) {
    versions.insert(Value(r, "version"));
    hashes.insert(Value(r, "config_hash"));
    variants.insert(r.variant);
    paradigms.insert(r.paradigm);
    if (seeds.find(r.scenario) == seeds.end()) scenario_order.push_back(r.scenario);
    seeds[r.scenario].insert(r.seed);
    failed += r.Failed() ? 1 : 0;
  }
  double process_wall = 0.0;
  int timed = 0;
  if (!in.wall_clock_csv.empty()) {
    const auto table = ParseCsv(in.wall_clock_csv);
    for (std::size_t i = 1; i < table.size(); ++i) {
      if (table[i].size() < 4) continue;
      process_wall += std::atof(table[i][3].c_str());
      ++timed;
    }
  }
  auto row = [&h](const std::string& k, const std::string& v) {
    h << "<tr><th>" << HtmlEscape(k) << "</th><td>" << HtmlEscape(v) << "</td></tr>\n";
  };
  auto join = [](const std::set<std::string>& s) {
    std::string out;
    for (const std::string& x : s) out += (out.empty() ? "" : ", ") + x;
    return out;
  };
  h << "<section id=\"experiment\">\n<h2>The experiment</h2>\n<table>\n";
  row("name", Get(in.sweep, "experiment", "(no sweep.json)"));
  const std::string desc = Description(in.experiment_yaml);
  if (!desc.empty()) row("description", desc);
  row("experiment file", Get(in.sweep, "experiment_file"));
  row("version (git)", join(versions));
  row("configuration hash", in.experiment_yaml.empty() ? "not recorded"
                                                        : scenarios::HashText(in.experiment_yaml) +
                                                              " (experiment.yaml); " + std::to_string(hashes.size()) +
                                                              " run configurations (config_hash per run below)");
  std::string seed_text;
  for (const std::string& s : scenario_order) {
    std::string list;
    for (int x : seeds[s]) list += (list.empty() ? "" : " ") + std::to_string(x);
    seed_text += (seed_text.empty() ? "" : "; ") + s + ": " + list;
  }
  row("seeds", seed_text);
  row("paradigms", join(paradigms));
  row("variants", join(variants));
  row("runs", std::to_string(in.rows.size()) + ", " + std::to_string(failed) + " failed");
  row("date (UTC)", Get(in.sweep, "started_utc") + " to " + Get(in.sweep, "finished_utc", "?"));
  row("machine", Get(in.sweep, "host") + ", " + Get(in.sweep, "cpu", "cpu not recorded") + ", " +
                     Get(in.sweep, "cores", "?") + " cores");
  const std::string wall = Get(in.sweep, "wall_s", "");
  row("wall time", (wall.empty() ? std::string("sweep not recorded") : "sweep " + Fixed(std::atof(wall.c_str()), 0) + " s") +
                       (timed > 0 ? "; runs " + Fixed(process_wall, 0) + " s summed over " + std::to_string(timed) +
                                        " processes (wall_clock.csv)"
                                  : ""));
  h << "</table>\n</section>\n";
}

void HeadlineSection(const HtmlReportInputs& in, const ReportOptions& options, std::ostream& h) {
  const std::vector<ReportGroup> groups = GroupRows(in.rows);
  const BootstrapOptions& bo = options.bootstrap;
  h << "<section id=\"headline\">\n<h2>Results per scenario and paradigm</h2>\n<p class=\"note\">Each cell: the mean "
    << "per run over the runs that did not fail, with its " << Fixed(100.0 * bo.level, 0)
    << "% percentile bootstrap interval (" << bo.resamples << " resamples, seed " << bo.seed
    << "); event counts give the total in parentheses. The same numbers as summary.md.</p>\n";
  for (const auto& [scenario, variant] : Sections(groups)) {
    h << "<h3>" << HtmlEscape(scenario) << (variant == "base" ? "" : ", variant " + HtmlEscape(variant)) << "</h3>\n";
    h << "<table class=\"headline\" data-scenario=\"" << HtmlEscape(scenario) << "\">\n<thead><tr><th>paradigm</th>"
      << "<th>runs</th><th>failed</th>";
    std::vector<const ReportMetric*> cols;
    for (const ReportMetric& m : ReportMetrics()) {
      if (m.paired || m.column == "goals_reached" || m.column == "hover_fraction") cols.push_back(&m);
    }
    for (const ReportMetric* m : cols) h << "<th>" << HtmlEscape(m->label) << "</th>";
    h << "</tr></thead>\n<tbody>\n";
    const ReportGroup* ref = nullptr;
    for (const ReportGroup& g : groups) {
      if (g.scenario != scenario || g.variant != variant) continue;
      if (g.paradigm == options.reference_paradigm) ref = &g;
      h << "<tr data-paradigm=\"" << HtmlEscape(g.paradigm) << "\">" << Td(g.paradigm)
        << TdNum(std::to_string(g.rows.size()), static_cast<double>(g.rows.size()))
        << TdNum(std::to_string(g.FailedCount()), g.FailedCount());
      for (const ReportMetric* m : cols) {
        const Interval iv = GroupMean(g, m->column, bo);
        std::string text = FormatInterval(iv, 2);
        if (m->count && iv.defined) text += " (" + Fixed(GroupTotal(g, m->column), 0) + ")";
        h << TdNum(text, iv.defined ? iv.estimate : NAN);
      }
      h << "</tr>\n";
    }
    h << "</tbody></table>\n";
    if (ref == nullptr) {
      h << "<p class=\"note\">No " << HtmlEscape(options.reference_paradigm) << " runs here: no paired changes.</p>\n";
      continue;
    }
    h << "<p class=\"note\">Change against " << HtmlEscape(options.reference_paradigm)
      << " on the same seeds (sum over the paired seeds / the reference's sum - 1; interval by a paired bootstrap "
         "over seeds):</p>\n<table class=\"paired\">\n<thead><tr><th>paradigm</th><th>pairs</th>";
    std::vector<const ReportMetric*> paired;
    for (const ReportMetric& m : ReportMetrics()) {
      if (m.paired) paired.push_back(&m);
    }
    for (const ReportMetric* m : paired) h << "<th>" << HtmlEscape(m->label) << "</th>";
    h << "</tr></thead>\n<tbody>\n";
    for (const ReportGroup& g : groups) {
      if (g.scenario != scenario || g.variant != variant || &g == ref) continue;
      int pairs = 0;
      std::string cells;
      for (const ReportMetric* m : paired) {
        const Interval iv = GroupChange(g, *ref, m->column, bo);
        pairs = std::max(pairs, iv.n);
        cells += TdNum(FormatChange(iv), iv.defined ? iv.estimate : NAN);
      }
      h << "<tr>" << Td(g.paradigm) << TdNum(std::to_string(pairs), pairs) << cells << "</tr>\n";
    }
    h << "</tbody></table>\n";
  }
  h << "</section>\n";
}

void ClaimsSection(const HtmlReportInputs& in, const ReportOptions& options, std::ostream& h) {
  const std::vector<std::string> variants = ClaimVariants(in.rows);
  std::vector<std::vector<ClaimResult>> results;
  for (const std::string& v : variants) results.push_back(EvaluateClaims(in.rows, options.bootstrap, v));
  h << "<section id=\"claims\">\n<h2>The paper's claims beside ours</h2>\n<p class=\"note\">Sec. V-A of the paper, "
       "one row per claim, judged on the runs that did not fail, for each variant side by side. A change is the "
       "paired relative change on the same seeds with its 95% bootstrap interval and the exact paired sign-flip "
       "test.</p>\n<p id=\"claims-sentence\">" << HtmlEscape(ClaimsSentence(in.rows, options)) << "</p>\n"
       "<table id=\"claims-table\">\n<thead><tr><th>claim</th><th>paper</th>";
  for (const std::string& v : variants) h << "<th>" << HtmlEscape(v) << ": ours</th><th>verdict</th>";
  h << "</tr></thead>\n<tbody>\n";
  for (std::size_t k = 0; k < PaperClaims().size(); ++k) {
    const PaperClaim& claim = PaperClaims()[k];
    h << "<tr data-claim=\"" << HtmlEscape(claim.id) << "\">" << Td(claim.text) << Td(claim.paper);
    for (const auto& r : results) {
      h << Td(r[k].ours) << "<td><span class=\"verdict v-" << Slug(r[k].verdict) << "\" title=\""
        << HtmlEscape(r[k].why) << "\">" << HtmlEscape(r[k].verdict) << "</span></td>";
    }
    h << "</tr>\n";
  }
  h << "</tbody></table>\n<p class=\"note\">The verdict rule (results/README.md): with fewer than " << kClaimMinRuns
    << " paired seeds (or runs), or a reference without events: <em>not enough runs to tell</em>. Else, taking the "
       "paper's direction as positive: the whole 95% interval below 0 with the sign-flip test's p below "
    << Fixed(kClaimAlpha, 2)
    << " is <em>opposite</em>; the interval above 0 and reaching the paper's figure (or above 0 for a claim of "
       "direction only) with p below " << Fixed(kClaimAlpha, 2)
    << " is <em>reproduced</em>; the interval's far end short of the paper's figure is <em>not reproduced</em>; "
       "anything else is <em>not enough runs to tell</em>. \"No crash\" is reproduced with no crash in "
       "the runs, \"several crashes\" with at least 2 in each scenario. Hover over a verdict for its reason.</p>\n"
       "</section>\n";
}

void FiguresSection(const HtmlReportInputs& in, std::ostream& h) {
  h << "<section id=\"figures\">\n<h2>Figures</h2>\n";
  if (in.figures.empty()) {
    h << "<p class=\"note\">No figures: " << HtmlEscape(in.figures_note.empty() ? "none made" : in.figures_note)
      << ".</p>\n";
  }
  for (const auto& [name, png] : in.figures) {
    h << "<figure><img alt=\"" << HtmlEscape(name) << "\" src=\"data:image/png;base64," << Base64(png)
      << "\"><figcaption>" << HtmlEscape(name) << "</figcaption></figure>\n";
  }
  h << "</section>\n";
}

void CollisionsSection(const HtmlReportInputs& in, std::ostream& h) {
  int n = 0, clipped = 0;
  std::set<std::string> causes;
  std::ostringstream body;
  for (const SummaryRow& r : in.rows) {
    const auto it = in.collisions.find(r.run_id);
    if (it == in.collisions.end() || it->second.empty()) continue;
    const std::vector<std::string>& head = it->second.front();
    auto col = [&head](const std::vector<std::string>& row, const std::string& name) {
      const auto c = std::find(head.begin(), head.end(), name);
      const std::size_t i = static_cast<std::size_t>(c - head.begin());
      return c == head.end() || i >= row.size() ? std::string() : row[i];
    };
    const auto clips = in.clips.find(r.run_id);
    for (std::size_t i = 1; i < it->second.size(); ++i) {
      const std::vector<std::string>& row = it->second[i];
      if (row.size() < 2) continue;
      ++n;
      const std::string cause = col(row, "cause");
      causes.insert(cause);
      const double t = std::atof(col(row, "t_s").c_str());
      const double speed = std::atof(col(row, "robot_speed_mps").c_str());
      const bool hovering = col(row, "hovering") == "1", crash = col(row, "crash") == "1";
      body << "<tr data-cause=\"" << HtmlEscape(cause) << "\">" << Td(r.run_id) << Td(r.scenario) << Td(r.paradigm)
           << TdNum(std::to_string(r.seed), r.seed) << TdNum(Fixed(t, 2), t) << Td(col(row, "object"))
           << Td(cause) << TdNum(Fixed(speed, 2), speed) << Td(hovering ? "yes" : "no") << Td(crash ? "yes" : "no");
      std::string clip;
      if (clips != in.clips.end()) {
        const auto c = clips->second.find(static_cast<int>(i));
        if (c != clips->second.end()) clip = c->second;
      }
      if (clip.empty()) {
        body << "<td class=\"noclip\">none</td>";  // beyond max_per_run, or no clips recorded
      } else {
        ++clipped;
        body << "<td><a class=\"clip\" href=\"" << HtmlEscape(clip) << "\">" << HtmlEscape(fs::path(clip).filename().string())
             << "</a></td>";
      }
      body << "</tr>\n";
    }
  }
  h << "<section id=\"collisions\">\n<h2>Every collision</h2>\n<p class=\"note\">One row per collision encounter "
       "(collisions.csv of each run, crashes included), its cause by the rule of results/README.md; speed is the "
       "robot's at first contact, hovering that the planner had no path then. "
    << n << " encounters, " << clipped << " with a clip (3 s before to 1 s after the first contact). Click a "
       "header to sort.</p>\n<div class=\"filters\">filter <input id=\"collision-filter\" type=\"search\" "
       "placeholder=\"run, object, ...\"> cause <select id=\"collision-cause\"><option value=\"\">any</option>";
  for (const std::string& c : causes) h << "<option>" << HtmlEscape(c) << "</option>";
  h << "</select> shown: <span id=\"collision-count\">" << n << "</span></div>\n"
    << "<table id=\"collision-table\" class=\"sortable\">\n<thead><tr><th>run</th><th>scenario</th><th>paradigm</th>"
       "<th>seed</th><th>time (s)</th><th>object</th><th>cause</th><th>speed (m/s)</th><th>hovering</th><th>crash</th>"
       "<th>clip</th></tr></thead>\n<tbody>\n"
    << body.str() << "</tbody></table>\n</section>\n";
}

void RunsSection(const HtmlReportInputs& in, std::ostream& h) {
  std::map<std::string, std::string> wall;
  if (!in.wall_clock_csv.empty()) {
    const auto table = ParseCsv(in.wall_clock_csv);
    for (std::size_t i = 1; i < table.size(); ++i) {
      if (table[i].size() >= 4) wall[table[i][0]] = table[i][3];
    }
  }
  h << "<section id=\"runs\">\n<h2>Every run</h2>\n<table id=\"run-table\" class=\"sortable\">\n<thead><tr>"
       "<th>run</th><th>scenario</th><th>variant</th><th>paradigm</th><th>seed</th><th>status</th>"
       "<th>collisions</th><th>moving</th><th>crashes</th><th>mean speed (m/s)</th><th>goals</th><th>sim time (s)</th>"
       "<th>wall (s)</th><th>clips</th><th>warnings</th><th>config_hash</th><th>failure</th></tr></thead>\n<tbody>\n";
  for (const SummaryRow& r : in.rows) {
    const auto clips = in.clips.find(r.run_id);
    const int nclips = clips == in.clips.end() ? 0 : static_cast<int>(clips->second.size());
    const auto w = wall.find(r.run_id);
    const double wall_s = w == wall.end() ? NAN : std::atof(w->second.c_str());
    const bool warned = r.Number("warnings") > 0;
    h << "<tr" << (r.Failed() ? " class=\"failed\"" : warned ? " class=\"warned\"" : "") << "><td><a href=\"runs/" << HtmlEscape(r.run_id)
      << "/metrics.json\">" << HtmlEscape(r.run_id) << "</a></td>" << Td(r.scenario) << Td(r.variant)
      << Td(r.paradigm) << TdNum(std::to_string(r.seed), r.seed) << Td(Value(r, "status"));
    for (const char* k : {"collisions", "collisions_moving", "crashes"}) {
      h << TdNum(r.Failed() ? "" : Value(r, k), r.Failed() ? NAN : r.Number(k));
    }
    h << TdNum(r.Failed() ? "" : Fixed(r.Number("mean_speed_mps"), 2), r.Failed() ? NAN : r.Number("mean_speed_mps"))
      << TdNum(r.Failed() ? "" : Value(r, "goals_reached"), r.Failed() ? NAN : r.Number("goals_reached"))
      << TdNum(Fixed(r.Number("sim_time_s"), 1), r.Number("sim_time_s")) << TdNum(Fixed(wall_s, 1), wall_s)
      << TdNum(std::to_string(nclips), nclips) << TdNum(Value(r, "warnings"), r.Number("warnings"))
      << Td(Value(r, "config_hash")) << Td(Value(r, "failure_reason"))
      << "</tr>\n";
  }
  h << "</tbody></table>\n</section>\n";
}

void AblationSection(const HtmlReportInputs& in, const ReportOptions& options, std::ostream& h) {
  const std::vector<ReportGroup> groups = GroupRows(in.rows);
  std::vector<std::string> variants;
  for (const ReportGroup& g : groups) {
    if (std::find(variants.begin(), variants.end(), g.variant) == variants.end()) variants.push_back(g.variant);
  }
  if (variants.size() < 2) return;
  const std::string base =
      std::find(variants.begin(), variants.end(), "base") != variants.end() ? "base" : variants.front();
  const BootstrapOptions& bo = options.bootstrap;
  h << "<section id=\"ablation\">\n<h2>Ablation</h2>\n<p class=\"note\">Each variant against " << HtmlEscape(base)
    << " for the same scenario, paradigm and seeds (paired change of the sums).</p>\n<table id=\"ablation-table\" "
       "class=\"sortable\">\n<thead><tr><th>scenario</th><th>paradigm</th><th>variant</th><th>runs</th>"
       "<th>collisions while moving</th><th>crashes</th><th>mean speed (m/s)</th><th>moving: change</th>"
       "<th>speed: change</th></tr></thead>\n<tbody>\n";
  for (const ReportGroup& g : groups) {
    const ReportGroup* ref = nullptr;
    for (const ReportGroup& r : groups) {
      if (r.scenario == g.scenario && r.paradigm == g.paradigm && r.variant == base) ref = &r;
    }
    const Interval moving = GroupMean(g, "collisions_moving", bo), crashes = GroupMean(g, "crashes", bo),
                   speed = GroupMean(g, "mean_speed_mps", bo);
    h << "<tr>" << Td(g.scenario) << Td(g.paradigm) << Td(g.variant)
      << TdNum(std::to_string(g.rows.size()), static_cast<double>(g.rows.size()))
      << TdNum(FormatInterval(moving, 2), moving.defined ? moving.estimate : NAN)
      << TdNum(FormatInterval(crashes, 2), crashes.defined ? crashes.estimate : NAN)
      << TdNum(FormatInterval(speed, 2), speed.defined ? speed.estimate : NAN);
    if (ref == nullptr || ref == &g) {
      h << Td("") << Td("");
    } else {
      const Interval cm = GroupChange(g, *ref, "collisions_moving", bo), cs = GroupChange(g, *ref, "mean_speed_mps", bo);
      h << TdNum(FormatChange(cm), cm.defined ? cm.estimate : NAN) << TdNum(FormatChange(cs), cs.defined ? cs.estimate : NAN);
    }
    h << "</tr>\n";
  }
  h << "</tbody></table>\n</section>\n";
}

std::string ReadBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace

std::string Base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {k[(v >> 18) & 63], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {k[(v >> 18) & 63], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += {k[(v >> 18) & 63], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string ReportHtml(const HtmlReportInputs& in, const ReportOptions& options) {
  std::ostringstream h;
  const std::string name = Get(in.sweep, "experiment", "sweep");
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>ASAA-Sim report: "
    << HtmlEscape(name) << "</title>\n<style>\n" << kCss << "\n</style>\n</head>\n<body>\n<h1>ASAA-Sim sweep report: "
    << HtmlEscape(name) << "</h1>\n";
  // the one line that differs between two makings of the page
  h << "<p id=\"generated\">Generated " << HtmlEscape(in.generated) << " by asaa report.</p>\n";
  h << "<nav><a href=\"#experiment\">experiment</a><a href=\"#headline\">results</a><a href=\"#claims\">paper's "
       "claims</a><a href=\"#figures\">figures</a><a href=\"#collisions\">collisions</a><a href=\"#runs\">runs</a>";
  std::set<std::string> variants;
  for (const SummaryRow& r : in.rows) variants.insert(r.variant);
  if (variants.size() > 1) h << "<a href=\"#ablation\">ablation</a>";
  h << "</nav>\n";
  ExperimentSection(in, h);
  HeadlineSection(in, options, h);
  ClaimsSection(in, options, h);
  FiguresSection(in, h);
  CollisionsSection(in, h);
  RunsSection(in, h);
  AblationSection(in, options, h);
  h << "<script>\n" << kScript << "\n</script>\n</body>\n</html>\n";
  return h.str();
}

std::string WriteReportHtml(const std::string& dir, const ReportOptions& options,
                            const std::vector<std::string>& figures, const std::string& figures_note) {
  HtmlReportInputs in;
  in.rows = ReadReportRows(dir);
  if (fs::exists(dir + "/sweep.json")) in.sweep = sim::ParseFlatJson(sim::ReadTextFile(dir + "/sweep.json"));
  if (fs::exists(dir + "/experiment.yaml")) in.experiment_yaml = sim::ReadTextFile(dir + "/experiment.yaml");
  if (fs::exists(dir + "/wall_clock.csv")) in.wall_clock_csv = sim::ReadTextFile(dir + "/wall_clock.csv");
  for (const std::string& f : figures) {
    in.figures.emplace_back(fs::path(f).stem().string(), ReadBytes(dir + "/" + f));
  }
  in.figures_note = figures_note;
  for (const SummaryRow& r : in.rows) {
    const fs::path run = fs::path(dir) / "runs" / r.run_id;
    if (fs::exists(run / "collisions.csv")) in.collisions[r.run_id] = ParseCsv(sim::ReadTextFile((run / "collisions.csv").string()));
    if (!fs::is_directory(run / "clips")) continue;
    for (const auto& e : fs::directory_iterator(run / "clips")) {
      const std::string f = e.path().filename().string();
      int n = 0;
      if (e.path().extension() != ".mp4" || std::sscanf(f.c_str(), "collision_%d_t", &n) != 1) continue;
      in.clips[r.run_id][n] = "runs/" + r.run_id + "/clips/" + f;
    }
  }
  in.generated = UtcNow();
  const std::string path = dir + "/report.html";
  sim::WriteFileAtomic(path, ReportHtml(in, options));
  return path;
}

}  // namespace asaa::tools
