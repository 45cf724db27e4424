#include "tools/experiment/regress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <stdexcept>

#include "sim/io/file.hpp"
#include "sim/io/json.hpp"
#include "sim/meters/metrics.hpp"
#include "tools/experiment/sweep.hpp"

namespace asaa::tools {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string>& Metrics() {
  static const std::vector<std::string> m = {"runs", "failed", "collisions", "collisions_moving", "crashes"};
  return m;
}

double Get(const RegressSums& s, const std::string& metric) {
  if (metric == "runs") return s.runs;
  if (metric == "failed") return s.failed;
  if (metric == "collisions") return s.collisions;
  if (metric == "collisions_moving") return s.collisions_moving;
  return s.crashes;
}

void Set(RegressSums* s, const std::string& metric, double v) {
  if (metric == "runs") s->runs = static_cast<int>(v);
  else if (metric == "failed") s->failed = static_cast<int>(v);
  else if (metric == "collisions") s->collisions = v;
  else if (metric == "collisions_moving") s->collisions_moving = v;
  else if (metric == "crashes") s->crashes = v;
}

std::string Num(double v) {
  char buf[32];
  if (v == std::floor(v) && std::fabs(v) < 1e15) {
    std::snprintf(buf, sizeof(buf), "%.0f", v);
  } else {
    std::snprintf(buf, sizeof(buf), "%.2f", v);
  }
  return buf;
}

}  // namespace

std::map<std::string, RegressSums> SumGroups(const std::vector<SummaryRow>& rows) {
  std::map<std::string, RegressSums> out;
  for (const SummaryRow& r : rows) {
    const std::string group =
        r.scenario + "/" + (r.variant == "base" || r.variant.empty() ? "" : r.variant + "/") + r.paradigm;
    RegressSums& s = out[group];
    ++s.runs;
    if (r.Failed()) {
      ++s.failed;
      continue;
    }
    for (const char* m : {"collisions", "collisions_moving", "crashes"}) {
      const double v = r.Number(m);
      if (std::isfinite(v)) Set(&s, m, Get(s, m) + v);
    }
  }
  return out;
}

std::string BaselineJson(const std::string& experiment, const std::map<std::string, RegressSums>& sums) {
  sim::JsonObject o;
  o.String("experiment", experiment);
  for (const auto& [group, g] : sums) {
    for (const std::string& m : Metrics()) o.Raw(group + "/" + m, Num(Get(g, m)));
  }
  return o.Lines();
}

std::map<std::string, RegressSums> ReadBaseline(const std::string& path) {
  std::map<std::string, std::string> flat;
  try {
    flat = sim::ParseFlatJson(sim::ReadTextFile(path));
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a baseline file (" + e.what() + ")");
  }
  std::map<std::string, RegressSums> out;
  for (const auto& [key, value] : flat) {
    if (key == "experiment") continue;
    const std::size_t slash = key.rfind('/');
    const std::string metric = slash == std::string::npos ? "" : key.substr(slash + 1);
    if (std::find(Metrics().begin(), Metrics().end(), metric) == Metrics().end()) {
      throw std::runtime_error(path + ": unknown key \"" + key + "\" (expected GROUP/METRIC with METRIC one of " +
                               "runs, failed, collisions, collisions_moving, crashes)");
    }
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0' || !std::isfinite(v) || v < 0.0) {
      throw std::runtime_error(path + ": \"" + key + "\": expected a number >= 0, got \"" + value + "\"");
    }
    Set(&out[key.substr(0, slash)], metric, v);
  }
  return out;
}

std::vector<RegressLine> CompareToBaseline(const std::map<std::string, RegressSums>& now,
                                           const std::map<std::string, RegressSums>& baseline,
                                           const RegressTolerance& tolerance) {
  std::set<std::string> groups;
  for (const auto& [g, s] : now) groups.insert(g);
  for (const auto& [g, s] : baseline) groups.insert(g);
  std::vector<RegressLine> lines;
  for (const std::string& g : groups) {
    const auto n = now.find(g);
    const auto b = baseline.find(g);
    if (n == now.end() || b == baseline.end()) {
      RegressLine l;
      l.group = g;
      l.metric = "runs";
      l.baseline = b == baseline.end() ? 0.0 : b->second.runs;
      l.now = n == now.end() ? 0.0 : n->second.runs;
      l.allowed = l.baseline;
      l.verdict = n == now.end() ? "MISSING" : "NEW";
      l.regression = true;
      lines.push_back(l);
      continue;
    }
    for (const std::string& m : Metrics()) {
      RegressLine l;
      l.group = g;
      l.metric = m;
      l.baseline = Get(b->second, m);
      l.now = Get(n->second, m);
      if (m == "runs") {
        l.allowed = l.baseline;
        l.regression = l.now != l.baseline;  // another experiment: compare nothing else blindly
        l.verdict = l.regression ? "CHANGED" : "ok";
      } else if (m == "failed") {
        l.allowed = 0.0;
        l.regression = l.now > 0.0;  // a failed run is always a regression
        l.verdict = l.regression ? "REGRESSION" : "ok";
      } else {
        l.allowed = l.baseline + std::max(tolerance.abs_tolerance, tolerance.rel_tolerance * l.baseline);
        l.regression = l.now > l.allowed;
        const double lower = l.baseline - std::max(tolerance.abs_tolerance, tolerance.rel_tolerance * l.baseline);
        l.verdict = l.regression ? "REGRESSION" : (l.now < lower ? "better" : "ok");
      }
      lines.push_back(l);
    }
  }
  return lines;
}

void PrintRegressTable(const std::vector<RegressLine>& lines, std::ostream& os) {
  std::size_t wg = 5;
  for (const RegressLine& l : lines) wg = std::max(wg, l.group.size());
  char buf[512];
  std::snprintf(buf, sizeof(buf), "%-*s  %-17s %8s %8s %8s  %s\n", static_cast<int>(wg), "group", "metric",
                "baseline", "now", "allowed", "verdict");
  os << buf;
  for (const RegressLine& l : lines) {
    // the bookkeeping lines (run and failure counts) only when they say something
    if ((l.metric == "runs" || l.metric == "failed") && l.verdict == "ok") continue;
    std::snprintf(buf, sizeof(buf), "%-*s  %-17s %8s %8s %8s  %s\n", static_cast<int>(wg), l.group.c_str(),
                  l.metric.c_str(), Num(l.baseline).c_str(), Num(l.now).c_str(), Num(l.allowed).c_str(),
                  l.verdict.c_str());
    os << buf;
  }
}

int RunRegress(const std::string& experiment_path, const RegressOptions& options, std::ostream& os) {
  const ExperimentConfig e = LoadExperiment(experiment_path);
  const SweepPlan plan = PlanSweep(e, experiment_path, options.sets);
  const std::string baseline =
      !options.baseline.empty()
          ? options.baseline
          : (fs::path(experiment_path).parent_path() / (e.name + "-baseline.json")).string();
  if (!options.update_baseline && !fs::exists(baseline)) {
    throw std::runtime_error(baseline + ": no baseline; make one deliberately with `asaa regress " +
                             experiment_path + " --update-baseline`");
  }
  const std::string out = options.out_dir.empty() ? "build/regress-" + e.name : options.out_dir;
  // start afresh unless resuming: results of an older build must not pass for this one's
  if (!options.resume && fs::exists(out + "/runs")) {
    if (!fs::exists(out + "/sweep.json")) {
      throw std::runtime_error(out + " holds something that is not a sweep: choose another --out");
    }
    fs::remove_all(out + "/runs");
  }
  SweepOptions so;
  so.out_dir = out;
  so.jobs = options.jobs;
  so.resume = options.resume;
  so.binary = options.binary;
  so.progress = &os;
  so.print_table = true;
  RunSweep(plan, so);
  const auto now = SumGroups(ReadSummary(out + "/summary.csv"));
  if (options.update_baseline) {
    fs::create_directories(fs::path(baseline).parent_path().empty() ? fs::path(".") : fs::path(baseline).parent_path());
    sim::WriteFileAtomic(baseline, BaselineJson(e.name, now));
    os << "regress: wrote the baseline " << baseline << " (" << now.size() << " groups)\n";
    int failed = 0;
    for (const auto& [g, s] : now) failed += s.failed;
    if (failed > 0) {
      os << "regress: warning: the baseline counts " << failed << " failed runs; they still fail regress\n";
    }
    return 0;
  }
  const std::vector<RegressLine> lines = CompareToBaseline(now, ReadBaseline(baseline), e.regress);
  int regressions = 0;
  for (const RegressLine& l : lines) regressions += l.regression ? 1 : 0;
  os << "\nregress " << e.name << " against " << baseline << " (allowed = baseline + max("
     << Num(e.regress.abs_tolerance) << ", " << Num(e.regress.rel_tolerance) << " x baseline)):\n";
  PrintRegressTable(lines, os);
  if (regressions > 0) {
    os << "regress: FAILED: " << regressions << " regressions (runs in " << out << ")\n";
    return 1;
  }
  os << "regress: passed\n";
  return 0;
}

}  // namespace asaa::tools
