#include "eval/stats/summary_json.h"

#include "eval/stats/quantile.h"

namespace trisense::eval {

nlohmann::ordered_json SummaryJson(const std::vector<double>& values) {
  if (values.empty()) return nullptr;
  const Stats s = Summarize(values);
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"p95", s.p95}, {"max", s.max}};
}

}  // namespace trisense::eval
