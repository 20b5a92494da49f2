// Weighted HALS non-negative factorisation (learning/nmf.h), used for eq. (1) of the anechoic
// demixer.
#include "demixing/nmf.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "demixing/seeded_random.h"

namespace crowdsynth::learn {
namespace {

TEST(Nmf, FactorsAnExactNonNegativeProduct) {
  SeededRandom rng(5, 0);
  Eigen::MatrixXd a(30, 3), h(3, 12);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = rng.uniform();
  for (Eigen::Index i = 0; i < h.size(); ++i)
    h.data()[i] = rng.uniform() < 0.3 ? 0.0 : rng.uniform();
  const Eigen::MatrixXd p = a * h;
  Eigen::MatrixXd start(3, 12);
  for (Eigen::Index i = 0; i < start.size(); ++i) start.data()[i] = 0.1 + rng.uniform();
  NmfOptions o;
  o.iterations = 3000;
  o.tolerance = 0.0;
  const NmfResult r = nonnegative_factorization(p, Eigen::VectorXd::Ones(30), start, {}, o);
  EXPECT_GE(r.a.minCoeff(), 0.0);
  EXPECT_GE(r.h.minCoeff(), 0.0);
  EXPECT_LT((p - r.a * r.h).norm() / p.norm(), 1e-3);
}

TEST(Nmf, RowWeightsChangeTheFit) {
  // Rank-1 fit of a rank-2 matrix: a heavily weighted row is fitted better.
  Eigen::MatrixXd p(2, 2);
  p << 1, 0, 0, 1;
  Eigen::VectorXd rho(2);
  rho << 100.0, 1.0;
  const NmfResult r =
      nonnegative_factorization(p, rho, Eigen::MatrixXd::Constant(1, 2, 0.5), {}, {});
  const Eigen::MatrixXd e = p - r.a * r.h;
  EXPECT_LT(e.row(0).norm(), e.row(1).norm());
}

TEST(Nmf, BadInputsThrow) {
  const Eigen::MatrixXd p = Eigen::MatrixXd::Ones(3, 4);
  const Eigen::VectorXd rho = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(nonnegative_factorization(-p, rho, Eigen::MatrixXd::Ones(2, 4), {}, {}),
               std::invalid_argument);
  EXPECT_THROW(nonnegative_factorization(p, rho, Eigen::MatrixXd::Ones(2, 3), {}, {}),
               std::invalid_argument);
  EXPECT_THROW(
      nonnegative_factorization(p, Eigen::VectorXd::Ones(2), Eigen::MatrixXd::Ones(2, 4), {}, {}),
      std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth::learn
