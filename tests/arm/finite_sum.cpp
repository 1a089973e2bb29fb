// The guards' finite check by one sum (core/finite_sum.hpp): the same answer as Eigen's
// allFinite() for an infinity or a NaN at each position of vectors of every length up to 40
// (the vector passes' tails included), the largest finite doubles and signed zeros.
#include "apfc/core/finite_sum.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace apfc {
namespace {

TEST(FiniteSum, AgreesWithAllFiniteAtEveryPosition) {
  const double bad[3] = {std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN()};
  EXPECT_TRUE(allFiniteBySum(Vector(0)));
  for (int n = 1; n <= 40; ++n) {
    Vector x(n);
    for (int i = 0; i < n; ++i)
      x(i) = (i % 2 ? 1.0 : -1.0) * std::numeric_limits<double>::max() * ((i + 1) / (n + 1.0));
    x(0) = -0.0;
    ASSERT_TRUE(x.allFinite());
    EXPECT_TRUE(allFiniteBySum(x)) << n;
    for (int i = 0; i < n; ++i)
      for (double b : bad) {
        Vector y = x;
        y(i) = b;
        EXPECT_FALSE(allFiniteBySum(y)) << n << " " << i << " " << b;
        EXPECT_EQ(allFiniteBySum(y), y.allFinite());
      }
  }
}

}  // namespace
}  // namespace apfc
