#include "soilbin/calib/response_model.h"

#include <chrono>

namespace soilbin::calib {

Result<std::vector<std::vector<double>>> FunctionModel::EvaluateBatch(
    const std::vector<std::vector<double>>& points) {
  std::vector<std::vector<double>> out;
  out.reserve(points.size());
  for (const auto& p : points) {
    SOILBIN_ASSIGN_OR_RETURN(std::vector<double> y, f_(p));
    out.push_back(std::move(y));
  }
  return out;
}

Result<std::vector<std::vector<double>>> CountingModel::EvaluateBatch(
    const std::vector<std::vector<double>>& points) {
  const auto t0 = std::chrono::steady_clock::now();
  auto r = inner_->EvaluateBatch(points);
  wall_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++batches_;
  evaluations_ += static_cast<int>(points.size());
  return r;
}

}  // namespace soilbin::calib
