#pragma once
// The scenario's keys (internal to sim/scenario): for each, where it lives in
// the Scenario struct, its type, allowed range, unit and meaning. The table
// and what is written from it (the resolved YAML, `trisense keys`) are
// scenario_keys.cc; scenario.cc parses against it.

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "sim/scenario/scenario.h"

namespace trisense::sim::scenario_keys {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Allowed values of a numeric key; open ends exclude the bound.
struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  bool Contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (lo_open ? v <= lo : v < lo) return false;
    if (hi_open ? v >= hi : v > hi) return false;
    return true;
  }
  std::string Describe() const;  // "in [lo, hi]", "> lo", ...
};

enum class Type { kDouble, kInt, kBool, kUint64, kChoice };

// The values a kChoice key takes (its range stands for none).
const std::vector<std::string>& ChoicesOf(const std::string& key);
std::string ChoiceList(const std::string& key);  // "broom, tined, smooth"

// A key's value as the resolved YAML writes it.
std::string FormatValue(Type type, const void* member);

// One scenario key: where it lives in the struct, its type, range and meaning.
template <typename Owner>
struct Field {
  std::string key;
  Type type;
  std::function<void*(Owner&)> member;
  Range range;
  std::string unit;
  std::string doc;
};

// Every top-level key, and the keys of one landmark (landmarks[]).
const std::vector<Field<Scenario>>& ScenarioFields();
const std::vector<Field<LandmarkConfig>>& LandmarkFields();

}  // namespace trisense::sim::scenario_keys
