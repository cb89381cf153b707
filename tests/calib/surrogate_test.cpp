#include "soilbin/calib/surrogate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace soilbin::calib {
namespace {

TEST(CalibSurrogate, InterpolatesAndReproducesLinearFunctionsExactly) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd x(12, 3);
  for (int i = 0; i < x.rows(); ++i)
    for (int j = 0; j < 3; ++j) x(i, j) = u(rng);
  // A linear function lies in the span of the tail: the RBF weights vanish and it is exact
  // everywhere, not only at the centres.
  Eigen::VectorXd y(12);
  for (int i = 0; i < 12; ++i) y(i) = 2.0 + 3.0 * x(i, 0) - x(i, 1) + 0.5 * x(i, 2);
  auto s = RbfSurrogate::Fit(x, y, 0.0);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  Eigen::Vector3d p(0.3, -0.7, 0.9);
  EXPECT_NEAR(s->Predict(p), 2.0 + 0.9 + 0.7 + 0.45, 1e-9);
  const Eigen::VectorXd g = s->Gradient(p);
  EXPECT_NEAR(g(0), 3.0, 1e-8);
  EXPECT_NEAR(g(1), -1.0, 1e-8);
  EXPECT_NEAR(g(2), 0.5, 1e-8);
  // A nonlinear function is interpolated at the centres and the gradient matches finite
  // differences of the prediction.
  for (int i = 0; i < 12; ++i) y(i) = std::exp(x(i, 0)) * std::sin(x(i, 1)) + x(i, 2) * x(i, 2);
  auto t = RbfSurrogate::Fit(x, y, 0.0);
  ASSERT_TRUE(t.ok());
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(t->Predict(x.row(i).transpose()), y(i), 1e-8);
  const Eigen::VectorXd gt = t->Gradient(p);
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d a = p, b = p;
    a(j) += 1e-6;
    b(j) -= 1e-6;
    EXPECT_NEAR(gt(j), (t->Predict(a) - t->Predict(b)) / 2e-6, 1e-5);
  }
}

TEST(CalibSurrogate, RefusesTooFewOrDependentPoints) {
  Eigen::MatrixXd x(3, 3);
  x << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  EXPECT_FALSE(RbfSurrogate::Fit(x, Eigen::VectorXd::Ones(3)).ok());
  Eigen::MatrixXd flat(5, 2);  // All on the line x_1 = x_0.
  flat << 0, 0, 0.2, 0.2, 0.4, 0.4, -0.3, -0.3, 0.9, 0.9;
  auto r = RbfSurrogate::Fit(flat, Eigen::VectorXd::Ones(5));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("affinely dependent"), std::string::npos);
}

}  // namespace
}  // namespace soilbin::calib
