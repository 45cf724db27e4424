#include "tools/bench/against.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <stdexcept>

#include "core/pipeline.hpp"
#include "sim/io/file.hpp"
#include "sim/io/json.hpp"
#include "tools/bench/bench.hpp"
#include "tools/experiment/option_error.hpp"
#include "tools/experiment/process_pool.hpp"

namespace asaa::tools {
namespace {

namespace fs = std::filesystem;

// what differs from run to run of the same build: not an outcome
bool IsTimingKey(const std::string& key) {
  return key == "wall_time_s" || key == "real_time_factor" || key == "version";
}

void CheckRequest(const AgainstRequest& r) {
  std::error_code ec;
  if (!fs::is_regular_file(r.against, ec) || ::access(r.against.c_str(), X_OK) != 0)
    throw OptionError("--against", "not an executable file: " + r.against);
  if (r.scenarios.empty()) throw OptionError("--loops", "no scenario to fly");
  for (const std::string& s : r.scenarios) {
    if (!fs::is_regular_file(s, ec)) throw OptionError("--loops", "no such scenario file: " + s);
  }
  for (const std::string& p : r.paradigms) {
    try {
      (void)core::ParseParadigm(p);
    } catch (const std::invalid_argument& e) {
      throw OptionError("--paradigms", e.what());
    }
  }
  if (r.seeds < 1) throw OptionError("--pair-seeds", "expected at least 1 seed");
  if (!(r.seconds > 0.0)) throw OptionError("--pair-seconds", "expected a positive sim time");
}

std::string Stem(const std::string& scenario) { return fs::path(scenario).stem().string(); }

// what a run's metrics.json says, and its CPU time
PairRun ReadRun(const std::string& metrics, double cpu_s) {
  std::map<std::string, std::string> nested;
  const auto m = sim::ParseFlatJson(metrics, &nested);
  PairRun r;
  r.cpu_s = cpu_s;
  r.sim_s = std::stod(m.at("sim_time_s"));
  const auto t = nested.find("timings_us");
  if (t != nested.end()) {
    const auto us = sim::ParseFlatJson(t->second);
    const auto map = us.find("map");
    if (map != us.end()) r.map_us = std::stod(map->second);
  }
  return r;
}

// both builds fly the pair at once; each child's CPU time from the pool
BenchPair FlyPair(const AgainstRequest& r, const std::string& scenario, int seed, const std::string& paradigm) {
  const std::string id = Stem(scenario) + "_" + paradigm + "_s" + std::to_string(seed);
  // this process's image even when the file is rebuilt during a long comparison
  const std::string bins[2] = {r.against, "/proc/self/exe"};
  const std::string dirs[2] = {r.out + "/other/" + id, r.out + "/this/" + id};
  PoolExit exits[2];
  PoolHooks hooks;
  hooks.start = [&](std::size_t i) {
    fs::create_directories(dirs[i]);
    return PoolTask{{bins[i], "run", scenario, "--seed", std::to_string(seed), "--paradigm", paradigm,
                     "--out", dirs[i], "--quiet", "--set", "task.timeout_s=" + sim::FormatDouble(r.seconds)},
                    dirs[i] + "/stdout.txt", dirs[i] + "/stderr.txt"};
  };
  hooks.ended = [&](std::size_t i, const PoolExit& e) { exits[i] = e; };
  hooks.stopped = [](std::size_t) {};
  if (RunPool({0, 1}, 2, hooks) != 0) throw std::runtime_error("bench --against: stopped");
  for (std::size_t i = 0; i < 2; ++i) {
    const int st = exits[i].wait_status;
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
      throw std::runtime_error("bench --against: " + (i == 0 ? r.against : std::string("this build")) + " run " + scenario + " --seed " + std::to_string(seed) +
                               " --paradigm " + paradigm + " failed (" +
                               (WIFEXITED(st) ? "exit " + std::to_string(WEXITSTATUS(st))
                                              : "signal " + std::to_string(WTERMSIG(st))) +
                               "); its stderr: " + dirs[i] + "/stderr.txt");
  }
  BenchPair p;
  p.scenario = scenario;
  p.seed = seed;
  p.paradigm = paradigm;
  const std::string metrics[2] = {sim::ReadTextFile(dirs[0] + "/metrics.json"),
                                  sim::ReadTextFile(dirs[1] + "/metrics.json")};
  p.other = ReadRun(metrics[0], exits[0].cpu_s);
  p.self = ReadRun(metrics[1], exits[1].cpu_s);
  p.differing = DifferingOutcomes(metrics[0], metrics[1]);
  return p;
}

std::string CsvRow(const BenchPair& p) {
  std::string differing;
  for (const std::string& k : p.differing) differing += (differing.empty() ? "" : ";") + k;
  char line[512];
  std::snprintf(line, sizeof(line), "%s,%d,%s,%s,%s,%s,%s,%s,%s,%s\n", p.scenario.c_str(), p.seed,
                p.paradigm.c_str(), sim::FormatDouble(p.other.cpu_s).c_str(),
                sim::FormatDouble(p.other.sim_s).c_str(), sim::FormatDouble(p.other.map_us).c_str(),
                sim::FormatDouble(p.self.cpu_s).c_str(), sim::FormatDouble(p.self.sim_s).c_str(),
                sim::FormatDouble(p.self.map_us).c_str(), differing.c_str());
  return line;
}

// a relative change sum(t) / sum(b) - 1 as the ratio sum(t) / sum(b)
Interval AsRatio(Interval i) {
  i.estimate += 1.0;
  i.lo += 1.0;
  i.hi += 1.0;
  return i;
}

PairedRatio Summarise(const std::string& scenario, const std::vector<const BenchPair*>& pairs) {
  PairedRatio s;
  s.scenario = scenario;
  s.pairs = static_cast<int>(pairs.size());
  std::vector<double> other_rate, self_rate, other_map, self_map;
  double other_cpu = 0.0, other_sim = 0.0, self_cpu = 0.0, self_sim = 0.0;
  for (const BenchPair* p : pairs) {
    if (p->differing.empty()) ++s.same_outcomes;
    other_rate.push_back(p->other.CpuPerSimS());
    self_rate.push_back(p->self.CpuPerSimS());
    other_map.push_back(p->other.map_us);
    self_map.push_back(p->self.map_us);
    other_cpu += p->other.cpu_s;
    other_sim += p->other.sim_s;
    self_cpu += p->self.cpu_s;
    self_sim += p->self.sim_s;
    s.other_map_us += p->other.map_us / static_cast<double>(pairs.size());
    s.self_map_us += p->self.map_us / static_cast<double>(pairs.size());
  }
  s.other_cpu_per_sim_s = other_sim > 0.0 ? other_cpu / other_sim : 0.0;
  s.self_cpu_per_sim_s = self_sim > 0.0 ? self_cpu / self_sim : 0.0;
  s.cpu = AsRatio(PairedRelativeChange(self_rate, other_rate));
  s.cpu_test = SignFlipTest(self_rate, other_rate);
  s.map = AsRatio(PairedRelativeChange(self_map, other_map));
  s.map_test = SignFlipTest(self_map, other_map);
  return s;
}

std::string RatioJson(const Interval& i, const SignFlip& t) {
  return sim::JsonObject()
      .Number("ratio", i.defined ? i.estimate : std::nan(""))
      .Number("lo", i.defined ? i.lo : std::nan(""))
      .Number("hi", i.defined ? i.hi : std::nan(""))
      .Number("sign_flip_p", t.p)
      .Inline();
}

std::string SummaryJson(const std::vector<PairedRatio>& summaries, const AgainstRequest& r, double load) {
  std::vector<std::string> rows;
  for (const PairedRatio& s : summaries) {
    rows.push_back(sim::JsonObject()
                       .String("scenario", s.scenario)
                       .Integer("pairs", s.pairs)
                       .Integer("same_outcomes", s.same_outcomes)
                       .Number("other_cpu_s_per_sim_s", s.other_cpu_per_sim_s)
                       .Number("this_cpu_s_per_sim_s", s.self_cpu_per_sim_s)
                       .Raw("cpu_per_sim_s", RatioJson(s.cpu, s.cpu_test))
                       .Number("other_map_us_per_frame", s.other_map_us)
                       .Number("this_map_us_per_frame", s.self_map_us)
                       .Raw("map_per_frame", RatioJson(s.map, s.map_test))
                       .Inline());
  }
  return sim::JsonObject()
      .String("against", r.against)
      .Integer("seeds", r.seeds)
      .Number("seconds", r.seconds)
      .Number("load_average", load)
      .String("ratio", "this / other: sum of the pairs' values, paired bootstrap 95% interval")
      .Raw("summaries", sim::JsonInlineList(rows))
      .Lines();
}

}  // namespace

std::vector<std::string> DifferingOutcomes(const std::string& metrics_a, const std::string& metrics_b) {
  const auto a = sim::ParseFlatJson(metrics_a);
  const auto b = sim::ParseFlatJson(metrics_b);
  std::vector<std::string> out;
  for (const auto& [key, value] : a) {
    if (IsTimingKey(key)) continue;
    const auto it = b.find(key);
    if (it != b.end() && it->second != value) out.push_back(key);
  }
  return out;
}

std::vector<PairedRatio> SummarisePairs(const std::vector<BenchPair>& pairs) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const BenchPair*>> by;
  std::vector<const BenchPair*> all;
  for (const BenchPair& p : pairs) {
    if (by.find(p.scenario) == by.end()) order.push_back(p.scenario);
    by[p.scenario].push_back(&p);
    all.push_back(&p);
  }
  std::vector<PairedRatio> out;
  for (const std::string& s : order) out.push_back(Summarise(s, by[s]));
  if (!all.empty()) out.push_back(Summarise("all", all));
  return out;
}

std::string AgainstTable(const std::vector<PairedRatio>& summaries, const AgainstRequest& request) {
  std::string out = "this build against " + request.against + ", side by side (seeds 1-" +
                    std::to_string(request.seeds) + ", at most " + sim::FormatDouble(request.seconds) +
                    " s each; ratio this / other,\n"
                    "paired bootstrap 95% interval, sign-flip p; CPU: the process's, start-up included)\n";
  char line[400];
  std::snprintf(line, sizeof(line), "%-24s %5s %9s %15s %27s %9s %25s %9s\n", "scenario", "pairs", "same out",
                "CPU s/sim s", "CPU ratio [95%]", "p", "map/frame ratio [95%]", "p");
  out += line;
  for (const PairedRatio& s : summaries) {
    char cpu[64], map[64];
    std::snprintf(cpu, sizeof(cpu), "%.4f -> %.4f", s.other_cpu_per_sim_s, s.self_cpu_per_sim_s);
    std::snprintf(map, sizeof(map), "%.3f [%.3f, %.3f]", s.map.estimate, s.map.lo, s.map.hi);
    char ratio[64];
    std::snprintf(ratio, sizeof(ratio), "%.3f [%.3f, %.3f]", s.cpu.estimate, s.cpu.lo, s.cpu.hi);
    std::snprintf(line, sizeof(line), "%-24s %5d %4d/%-4d %15s %27s %9.2g %25s %9.2g\n",
                  s.scenario.c_str(), s.pairs, s.same_outcomes, s.pairs, cpu, ratio, s.cpu_test.p, map,
                  s.map_test.p);
    out += line;
  }
  return out;
}

void BenchAgainst(const AgainstRequest& request, std::ostream& os, std::ostream& progress) {
  CheckRequest(request);
  const std::vector<std::string> paradigms = request.paradigms.empty() ? core::ParadigmNames() : request.paradigms;
  fs::create_directories(request.out);
  const std::string csv_path = request.out + "/pairs.csv";
  std::ofstream csv(csv_path, std::ios::trunc);
  if (!csv) throw OptionError("--out", "cannot write " + csv_path);
  csv << "scenario,seed,paradigm,other_cpu_s,other_sim_s,other_map_us,this_cpu_s,this_sim_s,this_map_us,"
         "differing_outcomes\n";
  csv.flush();
  const double load0 = LoadAverage();
  std::vector<BenchPair> pairs;
  for (const std::string& scenario : request.scenarios) {
    for (int seed = 1; seed <= request.seeds; ++seed) {
      for (const std::string& paradigm : paradigms) {
        pairs.push_back(FlyPair(request, scenario, seed, paradigm));
        csv << CsvRow(pairs.back());
        csv.flush();
        const BenchPair& p = pairs.back();
        char line[256];
        std::snprintf(line, sizeof(line), "bench --against: %s seed %d %s: CPU s/sim s %.4f -> %.4f%s\n",
                      Stem(scenario).c_str(), seed, paradigm.c_str(), p.other.CpuPerSimS(), p.self.CpuPerSimS(),
                      p.differing.empty() ? "" : " (outcomes differ)");
        progress << line << std::flush;
      }
    }
  }
  const std::vector<PairedRatio> summaries = SummarisePairs(pairs);
  const double load = std::max(load0, LoadAverage());
  os << AgainstTable(summaries, request);
  os << "load average " << sim::FormatDouble(load) << "; pairs in " << csv_path << "\n";
  if (!request.json.empty()) sim::WriteFileAtomic(request.json, SummaryJson(summaries, request, load));
}

}  // namespace asaa::tools
