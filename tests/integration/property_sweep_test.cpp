// The closed-loop property sweep over the configuration space: random
// configurations drawn from the schema's own bounds (every scalar key of a
// scenario, log-uniform where its range spans decades, every enum value),
// each flown for a few seconds of the street or the arena by the real asaa
// binary. Each draw must be refused by the loader with a message, or fly to
// its end: no crash, no hang (a wall-clock guard per run), no NaN in
// metrics.json, no run-time invariant warning (sim/meters/invariant_meter.hpp).
// Seeded: a failing draw prints the --set list that reproduces it.
// ASAA_PROPERTY_DRAWS sets the number of draws (CI: 24), ASAA_PROPERTY_SEED the seed.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "scenarios/episode.hpp"
#include "sim/config/yaml_config.hpp"
#include "sim/io/file.hpp"
#include "sim/io/json.hpp"
#include "sim/io/process.hpp"
#include "tests/testing/scratch_dir.hpp"

namespace asaa {
namespace {

// one drawable key: a scalar of the schema with its bounds or values
struct Key {
  std::string path;
  enum Kind { kDouble, kInt, kBool, kEnum } kind = kDouble;
  Check check;
};

// collects the scalar keys of a Serialize tree (lists, vectors and nulls left out)
class SchemaArchive {
 public:
  explicit SchemaArchive(std::string prefix, std::vector<Key>* out) : prefix_(std::move(prefix)), out_(out) {}
  template <class T>
  void Visit(const std::string& name, T* field, const Check& check = Check()) {
    const std::string path = prefix_.empty() ? name : prefix_ + "." + name;
    if constexpr (config::detail::IsOptional<T>::value) {
      typename T::value_type value{};  // a key that may be null: drawn as its value's kind
      Visit(name, &value, check);
    } else if constexpr (std::is_same_v<T, double>) {
      out_->push_back({path, Key::kDouble, check});
    } else if constexpr (std::is_same_v<T, int>) {
      out_->push_back({path, Key::kInt, check});
    } else if constexpr (std::is_same_v<T, bool>) {
      out_->push_back({path, Key::kBool, check});
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!check.one_of.empty()) out_->push_back({path, Key::kEnum, check});
    } else if constexpr (IsNamedEnum<T>::value) {
      Check named = check;
      named.one_of = NamesOf<T>();
      out_->push_back({path, Key::kEnum, named});
    } else if constexpr (config::detail::HasSerialize<T>::value) {
      SchemaArchive sub(path, out_);
      field->Serialize(&sub);
    }
  }
  template <class T>
  void Order(const std::string&, const T&, const std::string&, const T&, bool = false) {}
  void Limit(const std::string&, double, double, const std::string&) {}

 private:
  std::string prefix_;
  std::vector<Key>* out_;
};

std::vector<Key> DrawableKeys() {
  std::vector<Key> keys;
  scenarios::ScenarioConfig c;
  SchemaArchive a("", &keys);
  c.Serialize(&a);
  // not drawn: the task (start, goal, timeout, type: the scenario's own),
  // fault injection, the world file and the paradigm (drawn apart)
  std::vector<Key> out;
  for (const Key& k : keys) {
    if (k.path.rfind("task.", 0) == 0 || k.path.rfind("debug.", 0) == 0 || k.path == "world" ||
        k.path == "paradigm")
      continue;
    out.push_back(k);
  }
  return out;
}

std::string Text(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// a value within the key's documented bounds
std::string DrawValue(const Key& k, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  switch (k.kind) {
    case Key::kBool:
      return u(*rng) < 0.5 ? "false" : "true";
    case Key::kEnum:
      return k.check.one_of[static_cast<std::size_t>(u(*rng) * k.check.one_of.size()) % k.check.one_of.size()];
    default:
      break;
  }
  const double lo = k.check.lo, hi = k.check.hi;
  double v = 0.0;
  if (lo > 0.0 && hi / lo > 100.0) {
    v = lo * std::pow(hi / lo, u(*rng));  // log-uniform over decades
  } else if (lo >= 0.0 && hi > 100.0 * std::max(lo, 1e-3)) {
    v = lo + std::pow(10.0, std::log10(1e-3) + u(*rng) * (std::log10(hi) - std::log10(1e-3)));
  } else {
    v = lo + u(*rng) * (hi - lo);
  }
  v = std::min(std::max(v, lo), hi);
  if (k.kind == Key::kInt) return std::to_string(static_cast<long long>(std::llround(v)));
  return Text(v);
}

struct Draw {
  std::string scenario;
  std::string paradigm;
  std::vector<std::string> sets;
  [[nodiscard]] std::string Repro() const {
    std::string s = "tools/asaa run " + scenario + " --paradigm " + paradigm + " --duration 3 --strict";
    for (const std::string& x : sets) s += " --set '" + x + "'";
    return s;
  }
};

int EnvInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::atoi(v) : fallback;
}

TEST(PropertySweep, EveryDrawIsRefusedOrFliesWithItsInvariants) {
  const int draws = EnvInt("ASAA_PROPERTY_DRAWS", 24);
  const int seed = EnvInt("ASAA_PROPERTY_SEED", 1);
  const std::vector<Key> keys = DrawableKeys();
  ASSERT_GT(keys.size(), 150u);
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  const test::ScratchDir dir("property_sweep");
  int refused = 0, flew = 0;
  for (int i = 0; i < draws; ++i) {
    Draw d;
    d.scenario = rng() % 2 == 0 ? "scenarios/street.yaml" : "scenarios/arena.yaml";
    const auto& names = core::ParadigmNames();
    d.paradigm = names[rng() % names.size()];
    for (int j = 0; j < 3; ++j) {
      const Key& k = keys[rng() % keys.size()];
      d.sets.push_back(k.path + "=" + DrawValue(k, &rng));
    }
    // refused by the loader with its message, or flown
    bool loads = true;
    try {
      (void)scenarios::LoadScenario(d.scenario, d.sets);
    } catch (const config::ConfigError& e) {
      loads = false;
      ++refused;
      EXPECT_NE(std::string(e.what()).find(": "), std::string::npos) << d.Repro();
    }
    if (!loads) continue;
    ++flew;
    const std::string out = dir / ("d" + std::to_string(i));
    std::vector<std::string> argv = {"timeout", "300", ASAA_BINARY, "run", d.scenario, "--paradigm",
                                     d.paradigm, "--seed", std::to_string(seed), "--duration", "3",
                                     "--quiet", "--strict", "--out", out};
    for (const std::string& s : d.sets) {
      argv.push_back("--set");
      argv.push_back(s);
    }
    const sim::Captured c = sim::RunCapture(argv, true);
    EXPECT_NE(c.exit_code, 124) << "hang (over 300 s): " << d.Repro();
    EXPECT_EQ(c.exit_code, 0) << d.Repro() << "\n" << c.output;
    if (!std::filesystem::exists(out + "/metrics.json")) continue;
    const std::string json = sim::ReadTextFile(out + "/metrics.json");
    EXPECT_EQ(json.find("NaN"), std::string::npos) << d.Repro();
    EXPECT_EQ(json.find("nan"), std::string::npos) << d.Repro();
  }
  RecordProperty("refused", refused);
  RecordProperty("flew", flew);
  EXPECT_GT(flew, 0);
}

}  // namespace
}  // namespace asaa
