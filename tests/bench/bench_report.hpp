#pragma once
// What every benchmark prints: a readable table, and one JSON line per figure
// ({"bench", "metric", "value", "unit", "target", "better"}) for tools to collect.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

// A bench's own check of a result it cannot go on without: says which failed, and stops.
#define SM_ASSERT_BENCH(cond)                                                                  \
  do {                                                                                         \
    if (!(cond)) {                                                                             \
      std::fprintf(stderr, "%s:%d: the bench cannot go on: %s is false\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                            \
    }                                                                                          \
  } while (false)

namespace sm::bench {

inline bool quick_mode(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--quick") == 0) return true;
  return false;
}

// Wall time of fn() in seconds, median of `runs` runs.
template <typename Fn>
double median_seconds(int runs, Fn&& fn) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    fn();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

class Report {
 public:
  explicit Report(std::string bench) : bench_(std::move(bench)) {
    std::printf("%-44s %14s %-6s %12s\n", (bench_ + " metric").c_str(), "value", "unit", "target");
  }
  // `better` is "lower" or "higher"; a target without it is a baseline figure.
  void figure(const std::string& metric, double value, const std::string& unit, std::optional<double> target = {},
              const char* better = "lower") {
    char target_text[32] = "";
    if (target) std::snprintf(target_text, sizeof target_text, "%s %g", better[0] == 'l' ? "<=" : ">=", *target);
    std::printf("%-44s %14.6g %-6s %12s%s\n", metric.c_str(), value, unit.c_str(), target_text,
                target ? ((better[0] == 'l' ? value <= *target : value >= *target) ? "  ok" : "  MISSED") : "");
    lines_.push_back("{\"bench\": \"" + bench_ + "\", \"metric\": \"" + metric + "\", \"value\": " + number(value) +
                     ", \"unit\": \"" + unit + "\"" +
                     (target ? ", \"target\": " + number(*target) + ", \"better\": \"" + better + "\"" : "") + "}");
  }
  ~Report() {
    for (const auto& l : lines_) std::printf("%s\n", l.c_str());
  }

 private:
  static std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
  }
  std::string bench_;
  std::vector<std::string> lines_;
};

}  // namespace sm::bench
