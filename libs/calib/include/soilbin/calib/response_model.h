// The evaluator behind every calibration method: parameter points -> target responses.
//
// The DEM virtual tests, an analytic model of known truth and a fitted surrogate all implement
// ResponseModel, so each method is tested on analytic models first and then pointed at the DEM
// (apps/soilbin-calibrate wires the virtual tests in through the sweep runner). Points are full
// parameter vectors in natural units (CalibrationProblem::parameters order, fixed values filled
// in); responses come back in target order. A batch lets a DEM implementation run its points in
// parallel; a point that fails fails the batch (the caller decides whether to stop).
#ifndef SOILBIN_CALIB_RESPONSE_MODEL_H_
#define SOILBIN_CALIB_RESPONSE_MODEL_H_

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::calib {

class ResponseModel {
 public:
  virtual ~ResponseModel() = default;
  // One response vector (size = number of targets) per point.
  virtual Result<std::vector<std::vector<double>>> EvaluateBatch(
      const std::vector<std::vector<double>>& points) = 0;
  // Short description for reports ("DEM virtual tests", "analytic").
  virtual std::string Describe() const { return "model"; }
};

// A pointwise function as a ResponseModel (evaluated serially).
class FunctionModel : public ResponseModel {
 public:
  using Function = std::function<Result<std::vector<double>>(const std::vector<double>& point)>;
  explicit FunctionModel(Function f, std::string description = "function")
      : f_(std::move(f)), description_(std::move(description)) {}
  Result<std::vector<std::vector<double>>> EvaluateBatch(
      const std::vector<std::vector<double>>& points) override;
  std::string Describe() const override { return description_; }

 private:
  Function f_;
  std::string description_;
};

// Wraps a model and counts what the methods spend: points evaluated, batches and wall time.
class CountingModel : public ResponseModel {
 public:
  explicit CountingModel(ResponseModel* inner) : inner_(inner) {}
  Result<std::vector<std::vector<double>>> EvaluateBatch(
      const std::vector<std::vector<double>>& points) override;
  std::string Describe() const override { return inner_->Describe(); }
  int evaluations() const { return evaluations_; }
  int batches() const { return batches_; }
  double wall_seconds() const { return wall_seconds_; }

 private:
  ResponseModel* inner_;
  int evaluations_ = 0;
  int batches_ = 0;
  double wall_seconds_ = 0.0;
};

}  // namespace soilbin::calib

#endif  // SOILBIN_CALIB_RESPONSE_MODEL_H_
