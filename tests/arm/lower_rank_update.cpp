// The composite metric's record step (control/lower_rank_update.hpp): R <- c R + alpha Y^T Y on
// the lower triangle in one pass gives the bits of the route it replaced (R's lower triangle
// scaled by c, then Eigen's selfadjointView<Lower>().rankUpdate(Y^T, alpha)), on random data for
// the iiwa's 7 x 77 and 7 x 70 and small shapes that reach every tail of the vector passes; the
// upper triangle is not touched.
#include "apfc/control/lower_rank_update.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "apfc/core/types.hpp"

namespace apfc {
namespace {

TEST(LowerRankUpdate, TheBitsOfTheScaledEigenRankUpdate) {
  std::mt19937 gen(7);
  std::normal_distribution<double> nd;
  const int shapes[][2] = {{7, 77}, {7, 70}, {1, 1}, {1, 3}, {2, 5}, {3, 8}, {6, 13}, {7, 17}};
  for (const auto& s : shapes) {
    const int n = s[0], l = s[1];
    for (int trial = 0; trial < 20; ++trial) {
      const Matrix Y = Matrix::NullaryExpr(n, l, [&] { return nd(gen); }) * (trial + 1.0);
      const Matrix R0 = Matrix::NullaryExpr(l, l, [&] { return nd(gen); });
      const double c = 0.5 + 0.5 * std::uniform_real_distribution<double>()(gen);
      const double alpha = 0.01 * (trial % 3 == 0 ? 1.0 : std::abs(nd(gen)));
      Matrix expect = R0;
      for (int j = 0; j < l; ++j) expect.col(j).tail(l - j) *= c;
      expect.selfadjointView<Eigen::Lower>().rankUpdate(Y.transpose(), alpha);
      Matrix got = R0;
      std::vector<double> work(static_cast<std::size_t>(n) * l);
      lowerRankUpdate(got.data(), l, Y.data(), n, c, alpha, work.data());
      for (int j = 0; j < l; ++j)
        for (int i = 0; i < l; ++i) {
          const double want = i >= j ? expect(i, j) : R0(i, j);
          ASSERT_EQ(std::memcmp(&got(i, j), &want, sizeof(double)), 0)
              << n << " x " << l << " trial " << trial << " entry (" << i << ", " << j
              << "): " << got(i, j) << " against " << want;
        }
    }
  }
}

}  // namespace
}  // namespace apfc
