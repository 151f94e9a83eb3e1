// The flag checks of apps/commands.h: one parser per kind of value, each message naming the range.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "apps/commands.h"
#include "core/error.h"
#include "core/text.h"
#include "sim/scene.h"

namespace uwb::apps {
namespace {

// 86400, 0.01, 1e+12: whole numbers without an exponent up to 1e15.
std::string NumberText(double v) {
  char buf[32];
  if (v == std::floor(v) && std::fabs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%g", v);
  }
  return buf;
}

std::string RangeText(double lo, double hi, Lower lower) {
  return (lower == Lower::kOpen ? "(" : "[") + NumberText(lo) + ", " + NumberText(hi) + "]";
}

// "" when `text` is a finite number in the range (setting *value), else what is wrong.
std::string CheckNumber(const std::string& text, double lo, double hi, Lower lower, double* value) {
  double v = 0.0;
  if (!core::ParseFiniteDouble(text, &v)) return "expected a finite number, got '" + text + "'";
  const bool above = lower == Lower::kOpen ? v > lo : v >= lo;
  if (!above || v > hi) return "expected a number in " + RangeText(lo, hi, lower) + ", got '" + text + "'";
  *value = v;
  return "";
}

std::string CheckInteger(const std::string& text, long lo, long hi, long* value) {
  long v = 0;
  const bool decimal = !text.empty() && text.find_first_not_of("-0123456789") == std::string::npos;
  if (!decimal || !core::ParseInteger(text, &v) || v < lo || v > hi) {
    return "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + text + "'";
  }
  *value = v;
  return "";
}

std::string CheckSeed(const std::string& text, uint64_t* value) {
  uint64_t v = 0;
  const char* end = text.data() + text.size();
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  const auto result = std::from_chars(text.data(), end, v);
  if (!digits || result.ec != std::errc() || result.ptr != end) {
    return "expected a decimal integer in [0, " + std::to_string(std::numeric_limits<uint64_t>::max()) + "], got '" +
           text + "'";
  }
  *value = v;
  return "";
}

// A CLI11 validator from one of the checks above; `range` is what --help shows after the type.
template <typename Check>
CLI::Validator Checked(Check check, const std::string& range) {
  return CLI::Validator([check](std::string& text) { return check(text); }, range);
}

}  // namespace

std::string SceneFlagHelp() {
  return "Built-in scene (" + core::JoinList(sim::BuiltInSceneNames(), ", ") + ") or a scene YAML file";
}

CLI::Validator FiniteNumber() {
  return Checked(
      [](const std::string& text) {
        double v = 0.0;
        return CheckNumber(text, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                           Lower::kClosed, &v);
      },
      "finite");
}

CLI::Validator NumberIn(double lo, double hi, Lower lower) {
  return Checked(
      [=](const std::string& text) {
        double v = 0.0;
        return CheckNumber(text, lo, hi, lower, &v);
      },
      RangeText(lo, hi, lower));
}

CLI::Validator IntegerIn(long lo, long hi) {
  return Checked(
      [=](const std::string& text) {
        long v = 0;
        return CheckInteger(text, lo, hi, &v);
      },
      "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

CLI::Validator Seed() {
  return Checked(
      [](const std::string& text) {
        uint64_t v = 0;
        return CheckSeed(text, &v);
      },
      "[0, 2^64-1]");
}

void AddDurationAndRateFlags(CLI::App* cmd, double* duration_s, double* rate_hz, const std::string& duration_help,
                             const std::string& rate_help) {
  cmd->add_option("--duration", *duration_s, duration_help)->check(NumberIn(0.0, kMaxDurationS))->capture_default_str();
  cmd->add_option("--rate", *rate_hz, rate_help)
      ->check(NumberIn(0.0, kMaxRateHz, Lower::kOpen))
      ->capture_default_str();
}

void SetNumberFlag(const std::string& text, const char* flag, double* value, double lo, double hi, Lower lower) {
  if (text.empty()) return;
  const std::string why = CheckNumber(text, lo, hi, lower, value);
  if (!why.empty()) core::ThrowInputError(flag, why);
}

void SetIntegerFlag(const std::string& text, const char* flag, int* value, long lo, long hi) {
  if (text.empty()) return;
  long v = 0;
  const std::string why = CheckInteger(text, lo, hi, &v);
  if (!why.empty()) core::ThrowInputError(flag, why);
  *value = static_cast<int>(v);
}

void SetSeedFlag(const std::string& text, const char* flag, uint64_t* value) {
  if (text.empty()) return;
  const std::string why = CheckSeed(text, value);
  if (!why.empty()) core::ThrowInputError(flag, why);
}

}  // namespace uwb::apps
