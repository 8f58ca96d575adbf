#pragma once
// The keys of an option struct, listed once: each struct names its fields in
//
//   template <class Self, class V> static void Keys(Self& o, V& v) {
//     v({"radius_px", "px", "search radius at pyramid level 0", 1, 500}, o.radius_px);
//     v.Group("extractor", o.extractor);  // a nested option struct
//   }
//
// with unit, meaning and allowed range, and every use walks that list with a
// visitor: CheckOptions (the struct's Check()), the fusion configuration's
// reader, writer and `trisense keys`. Ranges are closed, [lo, hi]; bools and
// strings have none.

#include <cmath>
#include <string>
#include <vector>

#include "core/io/csv.h"
#include "core/io/status.h"

namespace trisense::core {

struct KeySpec {
  const char* name;
  const char* unit;
  const char* doc;
  double lo = 0.0;
  double hi = 0.0;
};

// "in [lo, hi]" for messages and docs.
inline std::string DescribeRange(const KeySpec& k) {
  return "in [" + FormatDouble(k.lo) + ", " + FormatDouble(k.hi) + "]";
}

// Checks every numeric key against its range; the first failure names the
// key, a nested struct's prefixed ("optimize.beta_max: must be in [...] (got 0)").
class KeyChecker {
 public:
  template <class T>
  void operator()(const KeySpec& k, const T& value) {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      const double v = static_cast<double>(value);
      if (status_.ok() && !(std::isfinite(v) && v >= k.lo && v <= k.hi))
        status_ = Status::Error(std::string(k.name) + ": must be " + DescribeRange(k) + " (got " +
                                FormatDouble(v) + ")");
    }
  }
  // A nested struct by its own Check() (its ranges, and any rule between its keys).
  template <class S>
  void Group(const char* name, const S& sub) {
    if (!status_.ok()) return;
    const Status checked = sub.Check();
    if (!checked.ok()) status_ = Status::Error(std::string(name) + "." + checked.message());
  }
  const Status& status() const { return status_; }

 private:
  Status status_ = Status::Ok();
};

// " (did you mean 'camera.fps'?)" for an unknown key: the first known key
// whose last part is the key's (a key given in the wrong section), else the
// nearest within three edits (a typo); "" when none is near. The scenario's
// keys and the fusion's both answer with it.
std::string DidYouMean(const std::string& key, const std::vector<std::string>& known);

template <class S>
Status CheckOptions(const S& options) {
  KeyChecker checker;
  S::Keys(options, checker);
  return checker.status();
}

}  // namespace trisense::core
