#include "tools/report/claims.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "tools/report/report.hpp"

namespace asaa::tools {
namespace {

// the runs of a claim: (task type, paradigm, seed) -> row, of one variant, not failed
using RunKey = std::tuple<std::string, std::string, int>;

std::string TaskType(const SummaryRow& r) {
  const auto it = r.values.find("scenario");
  return it == r.values.end() || it->second.empty() ? r.scenario : it->second;
}

// the variant the claims are judged on: "base" when present, else the first
std::string ClaimVariant(const std::vector<SummaryRow>& rows) {
  for (const SummaryRow& r : rows) {
    if (r.variant == "base") return r.variant;
  }
  return rows.empty() ? std::string() : rows.front().variant;
}


std::string Join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

}  // namespace

const std::vector<PaperClaim>& PaperClaims() {
  using K = PaperClaim::Kind;
  const std::vector<std::pair<std::string, std::string>> camera = {{"asaa", "yaw_planned"},
                                                                   {"rotating_velocity", "yaw_velocity"}};
  static const std::vector<PaperClaim> claims = {
      {"street_asaa_moving", "street: collisions while moving, asaa against yaw_velocity", K::kChange,
       {"street"}, "collisions_moving", {{"asaa", "yaw_velocity"}}, -0.83, -1, {}, "-83%"},
      {"arena_asaa_moving", "arena: collisions while moving, asaa against yaw_velocity", K::kChange,
       {"arena"}, "collisions_moving", {{"asaa", "yaw_velocity"}}, -0.95, -1, {}, "-95%"},
      {"arena_rotatable_moving",
       "arena: a rotatable camera, collisions while moving (rotating_velocity against yaw_velocity)",
       K::kChange, {"arena"}, "collisions_moving", {{"rotating_velocity", "yaw_velocity"}}, -0.85, -1, {},
       "-85%"},
      {"arena_planned_moving",
       "arena: planned gaze, collisions while moving (yaw_planned against yaw_velocity)", K::kChange,
       {"arena"}, "collisions_moving", {{"yaw_planned", "yaw_velocity"}}, -0.67, -1, {}, "-67%"},
      {"rotatable_no_crash", "no crash with a rotatable camera (asaa, rotating_velocity; both scenarios)",
       K::kNone, {"street", "arena"}, "crashes", {}, 0.0, 0, {"asaa", "rotating_velocity"}, "0 crashes"},
      {"fixed_several_crashes", "several crashes with a fixed camera (yaw_planned, yaw_velocity; in each scenario)",
       K::kSeveral, {"street", "arena"}, "crashes", {}, 0.0, 0, {"yaw_planned", "yaw_velocity"},
       "several"},
      {"arena_rotatable_speed",
       "arena: mean speed, rotatable against fixed camera (asaa/yaw_planned, rotating_velocity/yaw_velocity)",
       K::kChange, {"arena"}, "mean_speed_mps", camera, 0.25, +1, {}, "over +25%"},
      {"street_rotatable_speed",
       "street: mean speed, rotatable against fixed camera (asaa/yaw_planned, rotating_velocity/yaw_velocity)",
       K::kChange, {"street"}, "mean_speed_mps", camera, std::nan(""), -1, {}, "slightly lower"},
  };
  return claims;
}

std::string ChangeVerdict(const Interval& change, double p, double paper_change, int direction, std::string* why) {
  if (!change.defined || change.n < kClaimMinRuns) {
    *why = !change.defined && change.n > 0 ? "the reference has no events"
                                           : std::to_string(change.n) + " paired seeds, fewer than " +
                                                 std::to_string(kClaimMinRuns);
    return "not enough runs to tell";
  }
  // on the paper's side positive: x' = direction * x
  const double d = direction < 0 ? -1.0 : 1.0;
  const double lo = std::min(d * change.lo, d * change.hi), hi = std::max(d * change.lo, d * change.hi);
  const double c = std::isnan(paper_change) ? std::nan("") : std::abs(paper_change);
  const std::string side = direction < 0 ? "lower" : "higher";
  const bool significant = p < kClaimAlpha;
  const std::string p_text = "sign-flip p = " + Fixed(p, 3);
  if (hi < 0.0 && significant) {
    *why = "the whole interval is on the other side of 0, " + p_text;
    return "opposite";
  }
  if (lo > 0.0 && significant && (std::isnan(c) || hi >= c)) {
    *why = std::isnan(c) ? "the interval excludes 0: " + side + ", " + p_text
                         : "the interval excludes 0 and reaches the paper's " + Percent(d * c) + ", " + p_text;
    return "reproduced";
  }
  if (!std::isnan(c) && hi < c) {
    *why = lo > 0.0 ? "the same direction, but the interval stops short of the paper's " + Percent(d * c)
                    : "the interval excludes the paper's " + Percent(d * c);
    return "not reproduced";
  }
  *why = hi < 0.0 || lo > 0.0 ? "the interval excludes 0 but the sign-flip test does not reject (" + p_text + ")"
                              : "the interval spans 0";
  return "not enough runs to tell";
}

std::vector<std::string> ClaimVariants(const std::vector<SummaryRow>& rows) {
  std::vector<std::string> out;
  for (const SummaryRow& r : rows) {
    if (std::find(out.begin(), out.end(), r.variant) == out.end()) out.push_back(r.variant);
  }
  return out;
}

std::vector<ClaimResult> EvaluateClaims(const std::vector<SummaryRow>& rows, const BootstrapOptions& options,
                                        const std::string& which) {
  const std::string variant = which.empty() ? ClaimVariant(rows) : which;
  std::map<RunKey, const SummaryRow*> runs;
  for (const SummaryRow& r : rows) {
    if (r.variant != variant || r.Failed()) continue;
    runs[{TaskType(r), r.paradigm, r.seed}] = &r;
  }
  std::vector<ClaimResult> out;
  for (const PaperClaim& c : PaperClaims()) {
    ClaimResult res;
    res.claim = &c;
    if (c.kind == PaperClaim::Kind::kChange) {
      // pairs pooled over the paradigm pairs and the claim's scenarios
      std::vector<double> a, b;
      std::set<std::pair<std::string, int>> seeds;  // distinct (scenario, seed) among the pairs
      for (const auto& [treatment, reference] : c.pairs) {
        for (const auto& [key, row] : runs) {
          const auto& [type, paradigm, seed] = key;
          if (paradigm != treatment || std::find(c.scenarios.begin(), c.scenarios.end(), type) == c.scenarios.end())
            continue;
          const auto ref = runs.find({type, reference, seed});
          if (ref == runs.end()) continue;
          a.push_back(row->Number(c.metric));
          b.push_back(ref->second->Number(c.metric));
          seeds.insert({type, seed});
        }
      }
      res.change = PairedRelativeChange(a, b, CellOptions(options, c.id));
      res.test = SignFlipTest(a, b, CellOptions(options, c.id).seed);
      const int n_seeds = static_cast<int>(seeds.size());
      res.ours = FormatChange(res.change) + ", " +
                 (c.pairs.size() == 1 ? std::to_string(res.change.n) + " paired seeds"
                                      : std::to_string(res.change.n) + " pairs on " + std::to_string(n_seeds) + " seeds") +
                 (res.change.n > 0 ? ", sign-flip p = " + Fixed(res.test.p, 3) + (res.test.exact ? "" : " (Monte Carlo)")
                                   : std::string());
      res.verdict = ChangeVerdict(res.change, res.test.p, c.paper_change, c.direction, &res.why);
      if (n_seeds < kClaimMinRuns && res.verdict != "not enough runs to tell") {
        // pooled pairs of one seed are not independent: the threshold counts seeds
        res.verdict = "not enough runs to tell";
        res.why = std::to_string(n_seeds) + " seeds, fewer than " + std::to_string(kClaimMinRuns);
      }
    } else {
      // event totals over the claim's paradigms, per scenario
      std::vector<double> per_run;
      std::vector<std::string> parts;
      std::map<std::string, double> totals;
      int fewest = 1 << 30;  // runs of the scenario with the fewest
      for (const std::string& type : c.scenarios) {
        double total = 0.0;
        int n = 0;
        for (const auto& [key, row] : runs) {
          if (std::get<0>(key) != type ||
              std::find(c.paradigms.begin(), c.paradigms.end(), std::get<1>(key)) == c.paradigms.end())
            continue;
          const double v = row->Number(c.metric);
          if (!std::isfinite(v)) continue;
          total += v;
          per_run.push_back(v);
          ++n;
        }
        totals[type] = total;
        fewest = std::min(fewest, n);
        parts.push_back(type + " " + Fixed(total, 0) + " in " + std::to_string(n) + " runs");
      }
      const Interval mean = BootstrapMean(per_run, CellOptions(options, c.id));
      res.ours = Join(parts, ", ") + "; per run " + FormatInterval(mean, 2);
      double all = 0.0;
      for (const auto& [type, t] : totals) all += t;
      if (fewest < kClaimMinRuns) {
        res.verdict = "not enough runs to tell";
        res.why = "a scenario with " + std::to_string(fewest) + " runs, fewer than " + std::to_string(kClaimMinRuns);
      } else if (c.kind == PaperClaim::Kind::kNone) {
        res.verdict = all == 0.0 ? "reproduced" : "not reproduced";
        res.why = all == 0.0 ? "no crash in any of these runs" : Fixed(all, 0) + " crashes in these runs";
      } else {
        std::vector<std::string> short_of;
        for (const auto& [type, t] : totals) {
          if (t < 2.0) short_of.push_back(type);
        }
        res.verdict = short_of.empty() ? "reproduced" : "not reproduced";
        res.why = short_of.empty() ? "at least 2 in each scenario" : "fewer than 2 in " + Join(short_of, ", ");
      }
    }
    out.push_back(std::move(res));
  }
  return out;
}

}  // namespace asaa::tools
