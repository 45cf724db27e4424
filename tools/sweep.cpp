#include "tools/sweep.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "scenarios/episode.hpp"
#include "sim/meters/metrics.hpp"
#include "sim/config/yaml_config.hpp"

#ifndef ASAA_GIT_REVISION
#define ASAA_GIT_REVISION "unknown"
#endif

namespace asaa::tools {

namespace fs = std::filesystem;
using config::ConfigError;

namespace {

// ---- small helpers --------------------------------------------------------

/// "FILE:LINE:COL: " of the node at key_path (found through the loader's
/// own error text), or "FILE: " when it cannot be located.
std::string Where(const config::YamlTree& tree, const std::string& key_path) {
  try {
    const config::detail::Cursor c = config::detail::Cursor::At(tree, key_path);
    c.ExpectList(std::size_t{1} << 40, "x");  // always fails, with the location
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    const std::size_t k = w.find(key_path + ": ");
    if (k != std::string::npos && w.compare(0, 6, "--set ") != 0) return w.substr(0, k);
    if (w.compare(0, 6, "--set ") == 0) {
      const std::size_t c = w.find(": ");
      if (c != std::string::npos) return w.substr(0, c + 2);
    }
  }
  return tree.source_name() + ": ";
}

[[noreturn]] void FailAt(const config::YamlTree& tree, const std::string& key_path,
                         const std::string& msg) {
  throw ConfigError(Where(tree, key_path) + key_path + ": " + msg);
}

bool IsNameChar(char c, bool variant) {
  if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) return true;
  if (c == '_' || c == '-' || c == '.') return true;
  return variant && (c == '=' || c == ',' || c == '+');
}

/// Empty when `name` can be part of a run id, else what is wrong.
std::string BadName(const std::string& name, bool variant) {
  if (name.empty()) return "must not be empty";
  for (char c : name) {
    if (!IsNameChar(c, variant)) {
      return std::string("may hold only letters, digits and \"_-.") + (variant ? "=,+" : "") +
             "\", got \"" + name + "\"";
    }
  }
  if (name.find("__") != std::string::npos) return "must not contain \"__\", got \"" + name + "\"";
  if (name.find(".tmp.") != std::string::npos) return "must not contain \".tmp.\", got \"" + name + "\"";
  return "";
}

std::string SanitizeVariantName(std::string s) {
  for (char& c : s) {
    if (!IsNameChar(c, true)) c = '_';
  }
  while (s.find("__") != std::string::npos) s.replace(s.find("__"), 2, "_");
  return s;
}

std::string FormatDuration(double s) {
  if (!(s >= 0.0) || !std::isfinite(s)) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  } else if (t >= 60) {
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", t / 60, t % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%lds", t);
  }
  return buf;
}

std::string SignalName(int sig) {
  switch (sig) {
    case SIGABRT: return "SIGABRT";
    case SIGSEGV: return "SIGSEGV";
    case SIGKILL: return "SIGKILL";
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGHUP: return "SIGHUP";
    case SIGPIPE: return "SIGPIPE";
    case SIGALRM: return "SIGALRM";
    case SIGTRAP: return "SIGTRAP";
    case SIGXCPU: return "SIGXCPU";
    case SIGUSR1: return "SIGUSR1";
    case SIGUSR2: return "SIGUSR2";
    default: return "signal " + std::to_string(sig);
  }
}

/// The last `n` non-empty lines of a file, joined by " | " (at most ~600 chars).
std::string TailLines(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) lines.push_back(line);
  }
  std::string out;
  const std::size_t first = lines.size() > n ? lines.size() - n : 0;
  for (std::size_t i = first; i < lines.size(); ++i) out += (out.empty() ? "" : " | ") + lines[i];
  if (out.size() > 600) out = "..." + out.substr(out.size() - 600);
  return out;
}

// ---- variants -------------------------------------------------------------

struct VariantWithOrigin {
  ExperimentVariant variant;
  std::vector<std::string> set_paths;  // key path in the experiment file of each set
};

std::vector<VariantWithOrigin> ExpandVariantsWithOrigin(const ExperimentConfig& e) {
  std::vector<VariantWithOrigin> base;
  if (e.variants.empty()) {
    base.push_back({ExperimentVariant{e.grid.empty() ? "base" : "", {}}, {}});
  } else {
    for (std::size_t i = 0; i < e.variants.size(); ++i) {
      VariantWithOrigin v{e.variants[i], {}};
      for (std::size_t j = 0; j < v.variant.sets.size(); ++j) {
        v.set_paths.push_back("variants[" + std::to_string(i) + "].sets[" + std::to_string(j) + "]");
      }
      base.push_back(v);
    }
  }
  if (e.grid.empty()) return base;
  std::vector<VariantWithOrigin> out;
  for (const VariantWithOrigin& b : base) {
    // odometer over the grid axes, the first axis outermost
    std::vector<std::size_t> idx(e.grid.size(), 0);
    bool more = true;
    while (more) {
      VariantWithOrigin v = b;
      std::string suffix;
      for (std::size_t a = 0; a < e.grid.size(); ++a) {
        const std::string kv = e.grid[a].key + "=" + e.grid[a].values[idx[a]];
        suffix += (suffix.empty() ? "" : ",") + kv;
        v.variant.sets.push_back(kv);
        v.set_paths.push_back("grid[" + std::to_string(a) + "].values[" + std::to_string(idx[a]) + "]");
      }
      v.variant.name = SanitizeVariantName(b.variant.name.empty() ? suffix : b.variant.name + "," + suffix);
      out.push_back(v);
      more = false;
      for (std::size_t a = e.grid.size(); a-- > 0;) {
        if (++idx[a] < e.grid[a].values.size()) {
          more = true;
          break;
        }
        idx[a] = 0;
      }
    }
  }
  return out;
}

std::string ScenarioName(const ExperimentScenario& s) {
  return s.name.empty() ? fs::path(s.file).stem().string() : s.name;
}

bool Matches(const VideoSelector& v, const PlannedRun& r) {
  return (v.scenario.empty() || v.scenario == r.scenario) &&
         (v.paradigm.empty() || v.paradigm == r.paradigm) &&
         (v.variant.empty() || v.variant == r.variant) && (v.seed < 0 || v.seed == r.seed);
}

// ---- plan.csv -------------------------------------------------------------

const std::vector<std::string>& PlanColumns() {
  static const std::vector<std::string> c = {"index", "run_id", "scenario", "variant",
                                             "paradigm", "seed", "config_hash"};
  return c;
}

}  // namespace

std::string PlanCsv(const std::vector<PlannedRun>& runs) {
  std::string s;
  for (std::size_t i = 0; i < PlanColumns().size(); ++i) s += (i ? "," : "") + PlanColumns()[i];
  s += "\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const PlannedRun& r = runs[i];
    s += std::to_string(i) + "," + CsvField(r.id) + "," + CsvField(r.scenario) + "," +
         CsvField(r.variant) + "," + r.paradigm + "," + std::to_string(r.seed) + "," +
         r.config_hash + "\n";
  }
  return s;
}

std::vector<PlannedRun> ReadPlanCsv(const std::string& path) {
  const std::vector<std::vector<std::string>> rows = ParseCsv(ReadTextFile(path));
  if (rows.empty() || rows[0] != PlanColumns()) throw std::runtime_error(path + ": not a sweep plan");
  std::vector<PlannedRun> runs;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& f = rows[i];
    if (f.size() != PlanColumns().size()) {
      throw std::runtime_error(path + ":" + std::to_string(i + 1) + ": expected " +
                               std::to_string(PlanColumns().size()) + " fields");
    }
    PlannedRun r;
    r.id = f[1];
    r.scenario = f[2];
    r.variant = f[3];
    r.paradigm = f[4];
    r.seed = std::atoi(f[5].c_str());
    r.config_hash = f[6];
    runs.push_back(r);
  }
  return runs;
}

namespace {

// ---- child processes ------------------------------------------------------

volatile std::sig_atomic_t g_interrupt = 0;

void OnInterrupt(int sig) { g_interrupt = sig; }

/// Installs SIGINT/SIGTERM handlers for the lifetime of the object.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupt = 0;
    struct sigaction sa {};
    sa.sa_handler = &OnInterrupt;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

/// Starts argv[0] with stdout/stderr into files; the child gets its own
/// process group (a terminal's Ctrl-C reaches only the sweep, which then
/// stops the children) and dies with the sweep (PR_SET_PDEATHSIG).
pid_t Spawn(const std::vector<std::string>& argv, const std::string& stdout_path,
            const std::string& stderr_path) {
  const int out_fd = ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int err_fd = ::open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int in_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (out_fd < 0 || err_fd < 0 || in_fd < 0) {
    if (out_fd >= 0) ::close(out_fd);
    if (err_fd >= 0) ::close(err_fd);
    if (in_fd >= 0) ::close(in_fd);
    throw std::runtime_error(stderr_path + ": cannot create the run's log files");
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(in_fd, 0);
    ::dup2(out_fd, 1);
    ::dup2(err_fd, 2);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execv(args[0], args.data());
    const char msg[] = "asaa sweep: cannot execute the run binary\n";
    const ssize_t w = ::write(2, msg, sizeof(msg) - 1);
    (void)w;
    ::_exit(127);
  }
  ::close(out_fd);
  ::close(err_fd);
  ::close(in_fd);
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  return pid;
}

/// This machine's host name ("" when unknown).
std::string HostName() {
  char buf[256] = {};
  return ::gethostname(buf, sizeof(buf) - 1) == 0 ? std::string(buf) : std::string();
}

/// The CPU's model name from /proc/cpuinfo ("" when unknown).
std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
  }
  return "";
}

/// The running binary as children exec it: /proc/self/exe names this
/// process's image even when the file is rebuilt during a long sweep.
std::string SelfExe() { return "/proc/self/exe"; }

/// True when `binary run --help` mentions --video (the video feature exists).
bool RunSupportsVideo(const std::string& binary) {
  char tmpl[] = "/tmp/asaa-run-help-XXXXXX";
  const int fd = ::mkstemp(tmpl);
  if (fd < 0) return false;
  ::close(fd);
  bool ok = false;
  try {
    const pid_t pid = Spawn({binary, "run", "--help"}, tmpl, "/dev/null");
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    ok = ReadTextFile(tmpl).find("--video") != std::string::npos;
  } catch (const std::exception&) {
    ok = false;
  }
  std::remove(tmpl);
  return ok;
}

struct Running {
  std::size_t index = 0;  // into the shard's run list
  std::string tmp_dir;
  std::chrono::steady_clock::time_point start;
};

std::string FlatJson(const std::vector<std::pair<std::string, std::string>>& kv) {
  std::string s = "{\n";
  for (std::size_t i = 0; i < kv.size(); ++i) {
    s += "  \"" + kv[i].first + "\": " + kv[i].second + (i + 1 < kv.size() ? ",\n" : "\n");
  }
  return s + "}\n";
}

std::string JsonString(const std::string& v) {
  std::string s = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') {
      s += '\\';
      s += c;
    } else if (c == '\n') {
      s += "\\n";
    } else if (static_cast<unsigned char>(c) >= 0x20) {
      s += c;
    }
  }
  return s + "\"";
}

}  // namespace

// ---- files ------------------------------------------------------------------

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
      continue;
    }
    if (c == '"') {
      quoted = true;
      any = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
      any = true;
    } else if (c == '\n') {
      row.push_back(field);
      rows.push_back(row);
      row.clear();
      field.clear();
      any = false;
    } else if (c != '\r') {
      field += c;
      any = true;
    }
  }
  if (any || !field.empty() || !row.empty()) {
    row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

// ---- experiment -------------------------------------------------------------

ExperimentConfig LoadExperiment(const std::string& path, const std::vector<std::string>& sets) {
  config::YamlTree tree = config::YamlTree::FromFile(path);
  tree.ApplySets(sets);
  ExperimentConfig e;
  config::LoadYamlNode(tree, "", &e);

  auto check_name = [&](const std::string& key_path, const std::string& name, bool variant) {
    const std::string bad = BadName(name, variant);
    if (!bad.empty()) FailAt(tree, key_path, bad);
  };
  auto check_sets = [&](const std::string& key_path, const std::vector<std::string>& s) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::size_t eq = s[i].find('=');
      if (eq == std::string::npos || eq == 0) {
        FailAt(tree, key_path + "[" + std::to_string(i) + "]",
               "expected key.path=value, got \"" + s[i] + "\"");
      }
    }
  };
  check_name("name", e.name, false);
  if (e.scenarios.empty()) FailAt(tree, "scenarios", "expected at least one scenario");
  std::set<std::string> scenario_names;
  for (std::size_t i = 0; i < e.scenarios.size(); ++i) {
    const ExperimentScenario& s = e.scenarios[i];
    const std::string at = "scenarios[" + std::to_string(i) + "]";
    if (s.file.empty()) FailAt(tree, at + ".file", "must not be empty");
    const std::string name = ScenarioName(s);
    check_name(s.name.empty() ? at + ".file" : at + ".name", name, false);
    if (!scenario_names.insert(name).second) {
      FailAt(tree, s.name.empty() ? at + ".file" : at + ".name",
             "scenario name \"" + name + "\" used twice (give one a distinct `name`)");
    }
    if (s.seeds.values.empty()) FailAt(tree, at + ".seeds", "expected at least one seed");
    std::set<int> seen;
    for (int seed : s.seeds.values) {
      if (!seen.insert(seed).second) {
        FailAt(tree, at + ".seeds", "seed " + std::to_string(seed) + " listed twice");
      }
    }
    check_sets(at + ".sets", s.sets);
  }
  if (e.paradigms.empty()) FailAt(tree, "paradigms", "expected at least one paradigm");
  {
    std::set<std::string> seen;
    for (std::size_t i = 0; i < e.paradigms.size(); ++i) {
      if (!seen.insert(e.paradigms[i]).second) {
        FailAt(tree, "paradigms[" + std::to_string(i) + "]", "\"" + e.paradigms[i] + "\" listed twice");
      }
    }
  }
  check_sets("sets", e.sets);
  {
    std::set<std::string> keys;
    for (std::size_t i = 0; i < e.grid.size(); ++i) {
      const std::string at = "grid[" + std::to_string(i) + "]";
      if (e.grid[i].key.empty() || e.grid[i].key.find('=') != std::string::npos) {
        FailAt(tree, at + ".key", "expected a key path such as camera.fov_deg");
      }
      if (!keys.insert(e.grid[i].key).second) FailAt(tree, at + ".key", "key listed twice in the grid");
      if (e.grid[i].values.empty()) FailAt(tree, at + ".values", "expected at least one value");
    }
  }
  {
    std::set<std::string> names;
    for (std::size_t i = 0; i < e.variants.size(); ++i) {
      const std::string at = "variants[" + std::to_string(i) + "]";
      check_name(at + ".name", e.variants[i].name, true);
      if (!names.insert(e.variants[i].name).second) {
        FailAt(tree, at + ".name", "variant name \"" + e.variants[i].name + "\" used twice");
      }
      check_sets(at + ".sets", e.variants[i].sets);
    }
    std::set<std::string> expanded;
    for (const VariantWithOrigin& v : ExpandVariantsWithOrigin(e)) {
      if (!expanded.insert(v.variant.name).second) {
        FailAt(tree, e.grid.empty() ? "variants" : "grid",
               "two variants get the name \"" + v.variant.name + "\"");
      }
    }
  }
  {
    const std::string& size = e.clips.size;
    const std::size_t x = size.find('x');
    const bool ok = x != std::string::npos && x > 0 && x + 1 < size.size() &&
                    size.find_first_not_of("0123456789x") == std::string::npos && size.find('x', x + 1) == std::string::npos;
    if (!ok) FailAt(tree, "clips.size", "expected WxH in pixels, e.g. 960x540, got \"" + size + "\"");
  }
  for (std::size_t i = 0; i < e.video.size(); ++i) {
    const VideoSelector& v = e.video[i];
    const std::string at = "video[" + std::to_string(i) + "]";
    if (!v.scenario.empty() && scenario_names.count(v.scenario) == 0) {
      FailAt(tree, at + ".scenario", "no scenario named \"" + v.scenario + "\"");
    }
    if (!v.paradigm.empty() &&
        std::find(e.paradigms.begin(), e.paradigms.end(), v.paradigm) == e.paradigms.end()) {
      FailAt(tree, at + ".paradigm", "\"" + v.paradigm + "\" is not among the experiment's paradigms");
    }
  }
  return e;
}

std::vector<ExperimentVariant> ExpandVariants(const ExperimentConfig& experiment) {
  std::vector<ExperimentVariant> out;
  for (const VariantWithOrigin& v : ExpandVariantsWithOrigin(experiment)) out.push_back(v.variant);
  return out;
}

SweepPlan PlanSweep(const ExperimentConfig& e, const std::string& experiment_path,
                    const std::vector<std::string>& run_sets) {
  SweepPlan plan;
  plan.experiment = e;
  plan.experiment_path = experiment_path;
  std::shared_ptr<config::YamlTree> tree;  // parsed lazily, to locate errors
  auto where = [&](const std::string& key_path) {
    if (!tree) {
      try {
        tree = std::make_shared<config::YamlTree>(config::YamlTree::FromFile(experiment_path));
      } catch (const std::exception&) {
        return experiment_path + ": " + key_path + ": ";
      }
    }
    return Where(*tree, key_path) + key_path + ": ";
  };
  const std::vector<VariantWithOrigin> variants = ExpandVariantsWithOrigin(e);
  for (std::size_t si = 0; si < e.scenarios.size(); ++si) {
    const ExperimentScenario& s = e.scenarios[si];
    const std::string at = "scenarios[" + std::to_string(si) + "]";
    for (const VariantWithOrigin& v : variants) {
      // overrides in order: experiment, scenario, variant, command line
      std::vector<std::string> sets;
      std::vector<std::string> origins;
      for (std::size_t i = 0; i < e.sets.size(); ++i) {
        sets.push_back(e.sets[i]);
        origins.push_back("sets[" + std::to_string(i) + "]");
      }
      for (std::size_t i = 0; i < s.sets.size(); ++i) {
        sets.push_back(s.sets[i]);
        origins.push_back(at + ".sets[" + std::to_string(i) + "]");
      }
      for (std::size_t i = 0; i < v.variant.sets.size(); ++i) {
        sets.push_back(v.variant.sets[i]);
        origins.push_back(i < v.set_paths.size() ? v.set_paths[i] : "");
      }
      for (const std::string& r : run_sets) {
        sets.push_back(r);
        origins.push_back("");
      }
      scenarios::LoadedScenario loaded;
      try {
        loaded = scenarios::LoadScenario(s.file, sets);
      } catch (const std::exception& ex) {
        const std::string msg = ex.what();
        // an override's error: point at the line of the experiment file that holds it
        if (msg.compare(0, 6, "--set ") == 0) {
          for (std::size_t i = 0; i < sets.size(); ++i) {
            const std::string head = "--set " + sets[i] + ": ";
            if (!origins[i].empty() && msg.compare(0, head.size(), head) == 0) {
              throw ConfigError(where(origins[i]) + "scenario \"" + ScenarioName(s) + "\", variant \"" +
                                v.variant.name + "\": " + msg);
            }
          }
          throw ConfigError(msg);
        }
        throw ConfigError(where(at + ".file") + msg);
      }
      for (const std::string& p : e.paradigms) {
        for (int seed : s.seeds.values) {
          PlannedRun r;
          r.scenario = ScenarioName(s);
          r.scenario_file = s.file;
          r.scenario_type = loaded.config.task.type;
          r.variant = v.variant.name;
          r.paradigm = p;
          r.seed = seed;
          r.sets = sets;
          scenarios::LoadedScenario flown = loaded;
          scenarios::SetParadigm(&flown, p);
          r.config_hash = scenarios::HashText(flown.resolved_yaml);
          r.timeout_s = loaded.config.task.timeout_s;
          r.id = r.scenario + "__" + p + "__" + r.variant + "__s" + std::to_string(seed);
          for (const VideoSelector& vs : e.video) r.video = r.video || Matches(vs, r);
          plan.runs.push_back(r);
        }
      }
    }
  }
  return plan;
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

double EstimateRemainingWall(const std::vector<PlannedRun>& runs, const std::vector<RunProgress>& progress,
                             int jobs) {
  std::map<std::string, std::pair<double, int>> group_wall;  // scenario/variant -> (sum, n)
  double wall_sum = 0.0, sim_sum = 0.0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!progress[i].finished || progress[i].wall_s <= 0.0) continue;
    auto& g = group_wall[runs[i].scenario + "/" + runs[i].variant];
    g.first += progress[i].wall_s;
    ++g.second;
    wall_sum += progress[i].wall_s;
    sim_sum += progress[i].sim_s;
  }
  const double wall_per_sim = sim_sum > 0.0 ? wall_sum / sim_sum : 0.0;
  double left = 0.0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (progress[i].finished) continue;
    const auto g = group_wall.find(runs[i].scenario + "/" + runs[i].variant);
    const double expected = g != group_wall.end() ? g->second.first / g->second.second
                                                  : runs[i].timeout_s * wall_per_sim;
    left += std::max(0.0, expected - progress[i].wall_s);
  }
  return left / std::max(jobs, 1);
}

void ParseShard(const std::string& text, int* k, int* n) {
  const std::size_t slash = text.find('/');
  bool ok = slash != std::string::npos && slash > 0 && slash + 1 < text.size();
  if (ok) {
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (i != slash && !std::isdigit(static_cast<unsigned char>(text[i]))) ok = false;
    }
  }
  if (ok) {
    *k = std::atoi(text.substr(0, slash).c_str());
    *n = std::atoi(text.substr(slash + 1).c_str());
    ok = *n >= 1 && *k >= 1 && *k <= *n;
  }
  if (!ok) {
    throw std::invalid_argument("--shard " + text + ": expected K/N with 1 <= K <= N, e.g. 2/4");
  }
}

std::vector<PlannedRun> ShardRuns(const std::vector<PlannedRun>& runs, int k, int n) {
  std::vector<PlannedRun> out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(n)) == k - 1) out.push_back(runs[i]);
  }
  return out;
}

// ---- summary ------------------------------------------------------------------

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
  const std::vector<std::vector<std::string>> rows = ParseCsv(ReadTextFile(path));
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

std::vector<SummaryRow> WriteSummary(const std::string& out_dir, const std::vector<PlannedRun>& runs) {
  const std::vector<std::string> columns = SummaryColumns();
  std::string csv, wall;
  for (std::size_t i = 0; i < columns.size(); ++i) csv += (i ? "," : "") + columns[i];
  csv += "\n";
  wall = "run_id,wall_time_s,real_time_factor,process_wall_s,peak_rss_mb\n";
  std::vector<SummaryRow> rows;
  for (const PlannedRun& r : runs) {
    const std::string dir = out_dir + "/runs/" + r.id;
    const bool missing = !fs::exists(dir + "/metrics.json");
    SummaryRow row;
    if (missing) {
      // planned, no result: a row that says so, never a silent gap
      row.values = {{"paradigm", r.paradigm},
                    {"seed", std::to_string(r.seed)},
                    {"config_hash", r.config_hash},
                    {"status", "missing"},
                    {"failure_reason", "no result: the run's process or task died, was cancelled or never ran"}};
    } else {
      row.values = sim::ParseFlatJson(ReadTextFile(dir + "/metrics.json"));
    }
    row.values["run_id"] = r.id;
    row.values["variant"] = r.variant;
    row.run_id = r.id;
    row.variant = r.variant;
    row.scenario = r.scenario;
    row.paradigm = r.paradigm;
    row.seed = r.seed;
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const auto it = row.values.find(columns[i]);
      csv += (i ? "," : "") + CsvField(it == row.values.end() ? std::string() : it->second);
    }
    csv += "\n";
    if (missing) {
      rows.push_back(row);
      continue;
    }
    std::map<std::string, std::string> proc;
    if (fs::exists(dir + "/process.json")) proc = sim::ParseFlatJson(ReadTextFile(dir + "/process.json"));
    wall += CsvField(r.id) + "," + row.values["wall_time_s"] + "," + row.values["real_time_factor"] +
            "," + proc["process_wall_s"] + "," + proc["peak_rss_mb"] + "\n";
    rows.push_back(row);
  }
  sim::WriteFileAtomic(out_dir + "/summary.csv", csv);
  sim::WriteFileAtomic(out_dir + "/wall_clock.csv", wall);
  return rows;
}

void PrintSweepTable(const std::vector<SummaryRow>& rows, std::ostream& os) {
  struct Group {
    std::string scenario, variant, paradigm;
    int runs = 0, failed = 0, ok = 0;
    double collisions = 0, moving = 0, crashes = 0, speed = 0, goals = 0;
    std::vector<double> causes = std::vector<double>(sim::CollisionCauses().size(), 0.0);
    double hover = 0, precision = 0, recall = 0;
  };
  std::vector<Group> groups;
  std::set<std::string> variants;
  for (const SummaryRow& r : rows) {
    variants.insert(r.variant);
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) {
      return g.scenario == r.scenario && g.variant == r.variant && g.paradigm == r.paradigm;
    });
    if (it == groups.end()) {
      groups.push_back(Group{r.scenario, r.variant, r.paradigm});
      it = groups.end() - 1;
    }
    ++it->runs;
    if (r.Failed()) {
      ++it->failed;
      continue;
    }
    ++it->ok;
    it->collisions += r.Number("collisions");
    it->moving += r.Number("collisions_moving");
    it->crashes += r.Number("crashes");
    it->speed += r.Number("mean_speed_mps");
    it->goals += r.Number("goals_reached");
    for (size_t c = 0; c < sim::CollisionCauses().size(); ++c)
      it->causes[c] += r.Number("collisions_" + sim::CollisionCauses()[c]);
    it->hover += r.Number("hover_fraction");
    it->precision += r.Number("map_precision");
    it->recall += r.Number("map_recall");
  }
  const bool show_variant = variants.size() > 1;
  std::size_t wv = 7;
  for (const Group& g : groups) wv = std::max(wv, g.variant.size());
  char line[512];
  std::snprintf(line, sizeof(line), "%-10s %s%-18s %5s %6s %10s %7s %7s %10s %6s\n", "scenario",
                show_variant ? (std::string("variant") + std::string(wv - 7 + 1, ' ')).c_str() : "",
                "paradigm", "runs", "failed", "collisions", "moving", "crashes", "speed m/s", "goals");
  os << line;
  for (const Group& g : groups) {
    const double n = g.ok;
    std::string v = show_variant ? g.variant + std::string(wv - g.variant.size() + 1, ' ') : "";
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
  // the collisions by cause (results/README.md), hovering and the map's quality
  std::snprintf(line, sizeof(line), "\n%-10s %s%-18s %6s %7s %7s %9s %8s %7s %6s %6s\n", "scenario",
                show_variant ? (std::string("variant") + std::string(wv - 7 + 1, ' ')).c_str() : "",
                "paradigm", "hover", "unseen", "mapped", "untracked", "tracked", "hover%", "map P", "map R");
  os << line;
  for (const Group& g : groups) {
    if (g.ok == 0) continue;
    const double n = g.ok;
    std::string v = show_variant ? g.variant + std::string(wv - g.variant.size() + 1, ' ') : "";
    std::snprintf(line, sizeof(line), "%-10s %s%-18s %6.2f %7.2f %7.2f %9.2f %8.2f %7.1f %6.3f %6.3f\n",
                  g.scenario.c_str(), v.c_str(), g.paradigm.c_str(), g.causes[0] / n, g.causes[1] / n,
                  g.causes[2] / n, g.causes[3] / n, g.causes[4] / n, 100.0 * g.hover / n, g.precision / n,
                  g.recall / n);
    os << line;
  }
  os << "(means per run over runs that did not fail; causes: hover, unseen_static, mapped_static,\n"
        " untracked_pedestrian, tracked_pedestrian; map P/R: map_precision, map_recall)\n";
}

// ---- the sweep ----------------------------------------------------------------

// the exit text of a run folder's process when a signal from outside the run
// ended it (killed, out of memory, the machine stopping), else ""
std::string KilledFromOutside(const std::string& run_dir) {
  if (!fs::exists(run_dir + "/process.json")) return "";
  const auto p = sim::ParseFlatJson(ReadTextFile(run_dir + "/process.json"));
  const auto it = p.find("exit");
  if (it == p.end()) return "";
  for (const char* sig : {"SIGKILL", "SIGTERM", "SIGINT", "SIGHUP", "SIGQUIT", "SIGXCPU", "SIGPIPE"}) {
    if (it->second == std::string("killed by signal ") + sig) return it->second;
  }
  return "";
}

SweepResult RunSweep(const SweepPlan& plan, const SweepOptions& options) {
  std::ostream& os = options.progress ? *options.progress : std::cerr;
  if (options.out_dir.empty()) throw std::invalid_argument("sweep: no output folder (--out)");
  const std::string out = options.out_dir;
  const std::string runs_dir = out + "/runs";
  const std::vector<PlannedRun> runs = ShardRuns(plan.runs, options.shard_index, options.shard_count);
  const int jobs = std::max(1, options.jobs > 0 ? options.jobs : plan.experiment.jobs);
  const std::string binary = options.binary.empty() ? SelfExe() : options.binary;

  // a folder with runs is continued only on --resume
  if (fs::exists(runs_dir) && !options.resume) {
    std::size_t n = 0;
    for (const auto& entry : fs::directory_iterator(runs_dir)) {
      (void)entry;
      ++n;
    }
    if (n > 0) {
      throw std::runtime_error(runs_dir + " already holds " + std::to_string(n) +
                               " entries: pass --resume to continue that sweep, or choose another --out");
    }
  }
  fs::create_directories(runs_dir);
  sim::WriteFileAtomic(out + "/experiment.yaml", config::DumpYaml(plan.experiment));
  sim::WriteFileAtomic(out + "/plan.csv", PlanCsv(plan.runs));
  // what ran where and when (the report's "experiment" section); rewritten at the end
  const std::string started_utc = UtcNow();
  auto write_sweep_json = [&](const std::string& finished_utc, double wall_s) {
    std::vector<std::pair<std::string, std::string>> fields = {
        {"experiment", JsonString(plan.experiment.name)},
        {"experiment_file", JsonString(plan.experiment_path)},
        {"shard", JsonString(std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count))},
        {"runs_total", std::to_string(plan.runs.size())},
        {"runs_in_shard", std::to_string(runs.size())},
        {"started_utc", JsonString(started_utc)},
        {"host", JsonString(HostName())},
        {"cpu", JsonString(CpuModel())},
        {"cores", std::to_string(::sysconf(_SC_NPROCESSORS_ONLN))}};
    if (!finished_utc.empty()) {
      fields.emplace_back("finished_utc", JsonString(finished_utc));
      fields.emplace_back("wall_s", sim::FormatDouble(wall_s));
    }
    sim::WriteFileAtomic(out + "/sweep.json", FlatJson(fields));
  };
  write_sweep_json("", 0.0);

  // resume: drop unfinished temporary folders and runs made from another config
  std::vector<std::size_t> pending;
  SweepResult result;
  result.total = static_cast<int>(runs.size());
  if (options.resume) {
    for (const auto& entry : fs::directory_iterator(runs_dir)) {
      if (entry.path().filename().string().find(".tmp.") != std::string::npos) fs::remove_all(entry.path());
    }
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string dir = runs_dir + "/" + runs[i].id;
    if (fs::exists(dir + "/metrics.json")) {
      const auto m = sim::ParseFlatJson(ReadTextFile(dir + "/metrics.json"));
      const auto h = m.find("config_hash");
      if (h != m.end() && h->second == runs[i].config_hash) {
        const bool failed = m.count("status") && m.at("status") == "failed";
        const std::string outside = failed ? KilledFromOutside(dir) : "";
        if (!failed || (outside.empty() && !options.retry_failed)) {
          ++result.skipped;
          if (failed) ++result.failed;
          continue;
        }
        os << "sweep: " << runs[i].id << ": failed ("
           << (outside.empty() ? "--retry-failed" : outside + ", from outside the run") << "); running it again\n";
        fs::remove_all(dir);
        pending.push_back(i);
        continue;
      }
      os << "sweep: " << runs[i].id << ": its configuration changed since it ran; running it again\n";
    }
    if (fs::exists(dir)) fs::remove_all(dir);
    pending.push_back(i);
  }

  os << "sweep " << plan.experiment.name << ": " << runs.size() << " runs";
  if (options.shard_count > 1) {
    os << " (shard " << options.shard_index << "/" << options.shard_count << " of " << plan.runs.size() << ")";
  }
  if (result.skipped > 0) os << ", " << result.skipped << " already finished";
  os << ", " << jobs << " at a time, into " << out << "\n";

  bool video_hook_checked = false, video_supported = false;
  std::vector<RunProgress> progress(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) progress[i].finished = true;
  for (std::size_t i : pending) progress[i].finished = false;
  const auto t0 = std::chrono::steady_clock::now();
  InterruptGuard guard;
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  int finished = result.skipped;

  auto launch = [&](std::size_t i) {
    const PlannedRun& r = runs[i];
    const std::string tmp = runs_dir + "/" + r.id + ".tmp." + std::to_string(::getpid());
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    std::vector<std::string> argv = {binary, "run", r.scenario_file, "--paradigm", r.paradigm,
                                     "--seed", std::to_string(r.seed), "--out", tmp, "--quiet"};
    for (const std::string& s : r.sets) {
      argv.push_back("--set");
      argv.push_back(s);
    }
    if (r.video) {
      // video hook: the run command records DIR/video.mp4 once it has --video
      if (!video_hook_checked) {
        video_supported = RunSupportsVideo(binary);
        video_hook_checked = true;
        if (!video_supported) os << "sweep: `asaa run` has no --video yet; selected runs record none\n";
      }
      if (video_supported) argv.push_back("--video");
    }
    if (plan.experiment.clips.max_per_run > 0) {
      for (const std::string& a : {std::string("--clips"), std::to_string(plan.experiment.clips.max_per_run),
                                   std::string("--video-size"), plan.experiment.clips.size})
        argv.push_back(a);
    }
    const pid_t pid = Spawn(argv, tmp + "/stdout.txt", tmp + "/stderr.txt");
    running[pid] = Running{i, tmp, std::chrono::steady_clock::now()};
  };

  auto finish = [&](const Running& job, int status, const struct rusage& ru) {
    const PlannedRun& r = runs[job.index];
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - job.start).count();
    const double rss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss in KiB
    std::string exit_text;
    bool ok = false;
    if (WIFEXITED(status)) {
      exit_text = "exit status " + std::to_string(WEXITSTATUS(status));
      ok = WEXITSTATUS(status) == 0;
    } else if (WIFSIGNALED(status)) {
      exit_text = "killed by signal " + SignalName(WTERMSIG(status));
    } else {
      exit_text = "ended with wait status " + std::to_string(status);
    }
    std::string reason;
    if (ok && !fs::exists(job.tmp_dir + "/metrics.json")) {
      ok = false;
      reason = exit_text + " but no metrics.json";
    }
    std::string run_status;
    progress[job.index].finished = true;
    progress[job.index].wall_s = ok ? wall : 0.0;  // a failed run says nothing of the others' time
    if (ok) {
      const auto m = sim::ParseFlatJson(ReadTextFile(job.tmp_dir + "/metrics.json"));
      run_status = m.count("status") ? m.at("status") : "?";
      if (m.count("sim_time_s")) progress[job.index].sim_s = std::strtod(m.at("sim_time_s").c_str(), nullptr);
    } else {
      if (reason.empty()) reason = exit_text;
      const std::string tail = TailLines(job.tmp_dir + "/stderr.txt", 5);
      if (!tail.empty()) reason += ": " + tail;
      sim::RunMetrics m;
      m.scenario = r.scenario_type;
      m.paradigm = r.paradigm;
      m.seed = static_cast<std::uint64_t>(r.seed);
      m.version = ASAA_GIT_REVISION;
      m.config_hash = r.config_hash;
      m.status = "failed";
      m.failure_reason = reason;
      m.wall_time_s = wall;
      sim::WriteFileAtomic(job.tmp_dir + "/metrics.json", m.ToJson());
      run_status = "failed (" + exit_text + ")";
    }
    char num[64];
    std::string proc_wall = sim::FormatDouble(wall);
    std::snprintf(num, sizeof(num), "%.1f", rss_mb);
    sim::WriteFileAtomic(job.tmp_dir + "/process.json",
                         FlatJson({{"run_id", JsonString(r.id)},
                                   {"exit", JsonString(exit_text)},
                                   {"process_wall_s", proc_wall},
                                   {"peak_rss_mb", num}}));
    const std::string final_dir = runs_dir + "/" + r.id;
    if (fs::exists(final_dir)) fs::remove_all(final_dir);
    fs::rename(job.tmp_dir, final_dir);
    if (run_status.compare(0, 6, "failed") == 0) ++result.failed;
    ++result.ran;
    ++finished;
    const auto now = std::chrono::steady_clock::now();
    for (const auto& [pid, other] : running) {
      if (other.index != job.index) progress[other.index].wall_s = std::chrono::duration<double>(now - other.start).count();
    }
    const double eta = EstimateRemainingWall(runs, progress, jobs);
    os << "[" << finished << "/" << result.total << "] done " << (finished - result.failed) << " failed "
       << result.failed << " eta " << FormatDuration(eta) << " " << r.id << " " << run_status << "\n";
    os.flush();
  };

  while (next < pending.size() || !running.empty()) {
    while (g_interrupt == 0 && static_cast<int>(running.size()) < jobs && next < pending.size()) {
      launch(pending[next++]);
    }
    if (g_interrupt != 0) break;
    int status = 0;
    struct rusage ru {};
    const pid_t pid = ::wait4(-1, &status, WNOHANG, &ru);
    if (pid > 0) {
      const auto it = running.find(pid);
      if (it == running.end()) continue;  // not ours
      const Running job = it->second;
      running.erase(it);
      finish(job, status, ru);
      continue;
    }
    if (pid < 0 && errno != EINTR && errno != ECHILD) {
      throw std::runtime_error(std::string("sweep: wait failed: ") + std::strerror(errno));
    }
    struct timespec ts {0, 20 * 1000 * 1000};
    ::nanosleep(&ts, nullptr);
  }

  if (g_interrupt != 0) {
    // stop the children: TERM, then KILL after 2 s; their folders go
    for (const auto& [pid, job] : running) ::kill(pid, SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (!running.empty()) {
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, WNOHANG);
      if (pid > 0) {
        const auto it = running.find(pid);
        if (it != running.end()) {
          fs::remove_all(it->second.tmp_dir);
          running.erase(it);
        }
        continue;
      }
      if (pid < 0 && errno == ECHILD) break;
      if (std::chrono::steady_clock::now() > deadline) {
        for (const auto& [p, job] : running) ::kill(p, SIGKILL);
      }
      struct timespec ts {0, 20 * 1000 * 1000};
      ::nanosleep(&ts, nullptr);
    }
    const int sig = g_interrupt;
    throw std::runtime_error("sweep interrupted by " + SignalName(sig) + ": " + std::to_string(finished) +
                             " of " + std::to_string(result.total) + " runs finished and kept in " +
                             runs_dir + "; continue with --resume");
  }

  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_sweep_json(UtcNow(), result.wall_s);
  const std::vector<SummaryRow> rows = WriteSummary(out, runs);
  os << "sweep " << plan.experiment.name << ": " << result.total << " runs (" << result.ran << " run now, "
     << result.skipped << " kept), " << result.failed << " failed, " << FormatDuration(result.wall_s)
     << "; " << out << "/summary.csv\n";
  if (options.print_table) PrintSweepTable(rows, os);
  return result;
}

// ---- merge ----------------------------------------------------------------------

MergeResult MergeSweeps(const std::string& out_dir, const std::vector<std::string>& shard_dirs,
                        std::ostream& os, const std::string& plan_path) {
  if (shard_dirs.empty()) throw std::invalid_argument("merge: no shard folders given");
  // the plan: --plan, else the first shard's; every shard that has one must agree
  const std::string plan_file = plan_path.empty() ? shard_dirs[0] + "/plan.csv" : plan_path;
  const std::string plan_text = ReadTextFile(plan_file);
  std::vector<std::string> shards;
  for (const std::string& d : shard_dirs) {
    if (!plan_path.empty() && !fs::exists(d + "/plan.csv")) {
      os << "merge: " << d << " has no plan.csv (its task has not started): its runs have no result\n";
      continue;
    }
    if (ReadTextFile(d + "/plan.csv") != plan_text) {
      throw std::runtime_error("merge: " + d + "/plan.csv differs from " + plan_file +
                               ": the shards come from different experiments or overrides");
    }
    shards.push_back(d);
  }
  const std::vector<PlannedRun> runs = ReadPlanCsv(plan_file);
  fs::create_directories(out_dir + "/runs");
  std::vector<std::string> missing;
  int copied = 0;
  for (const PlannedRun& r : runs) {
    const std::string dst = out_dir + "/runs/" + r.id;
    // the shard that holds the run; copied when new here or changed (a run redone by a resume)
    bool found = false;
    for (const std::string& d : shards) {
      const std::string src = d + "/runs/" + r.id;
      if (!fs::exists(src + "/metrics.json")) continue;
      found = true;
      if (fs::exists(dst + "/metrics.json") &&
          ReadTextFile(dst + "/metrics.json") == ReadTextFile(src + "/metrics.json")) {
        break;
      }
      const std::string tmp = dst + ".tmp." + std::to_string(::getpid());
      fs::remove_all(tmp);
      fs::copy(src, tmp, fs::copy_options::recursive);
      if (fs::exists(dst)) fs::remove_all(dst);
      fs::rename(tmp, dst);
      ++copied;
      break;
    }
    // a run an earlier merge copied stays
    if (!found && !fs::exists(dst + "/metrics.json")) missing.push_back(r.id);
  }
  sim::WriteFileAtomic(out_dir + "/plan.csv", plan_text);
  for (const std::string& d : shards) {
    if (!fs::exists(d + "/experiment.yaml")) continue;
    sim::WriteFileAtomic(out_dir + "/experiment.yaml", ReadTextFile(d + "/experiment.yaml"));
    break;
  }
  const std::vector<SummaryRow> rows = WriteSummary(out_dir, runs);
  os << "merge: " << runs.size() << " runs from " << shards.size() << " of " << shard_dirs.size()
     << " shard folders into " << out_dir << "/summary.csv (" << copied << " copied now)\n";
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 5; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 5) list += ", ...";
    os << "merge: " << missing.size() << " of " << runs.size() << " runs are in no shard (" << list
       << "): summary.csv lists them with status \"missing\"; finish their shards with `asaa sweep "
          "EXPERIMENT --shard K/N --out SHARD --resume` (or `asaa slurm` again) and merge again\n";
  }
  PrintSweepTable(rows, os);
  return MergeResult{static_cast<int>(runs.size()), static_cast<int>(missing.size())};
}

FolderState InspectSweepFolder(const std::string& dir, const std::vector<PlannedRun>& runs) {
  FolderState st;
  st.runs = static_cast<int>(runs.size());
  for (const PlannedRun& r : runs) {
    const std::string run_dir = dir + "/runs/" + r.id;
    if (fs::exists(run_dir + "/metrics.json")) {
      const auto m = sim::ParseFlatJson(ReadTextFile(run_dir + "/metrics.json"));
      const auto h = m.find("config_hash");
      if (h != m.end() && h->second == r.config_hash) {
        const bool failed = m.count("status") && m.at("status") == "failed";
        if (!failed) {
          ++st.done;
          continue;
        }
        if (KilledFromOutside(run_dir).empty()) {
          ++st.failed;
          continue;
        }
      }
    }
    ++st.missing;
    st.missing_ids.push_back(r.id);
  }
  return st;
}

}  // namespace asaa::tools
