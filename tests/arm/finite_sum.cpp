// The guards' finite check by one reduction (core/finite_sum.hpp): the same answer as Eigen's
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
  EXPECT_TRUE(allEntriesFinite(Vector(0)));
  for (int n = 1; n <= 40; ++n) {
    Vector x(n);
    for (int i = 0; i < n; ++i)
      x(i) = (i % 2 ? 1.0 : -1.0) * std::numeric_limits<double>::max() * ((i + 1) / (n + 1.0));
    x(0) = -0.0;
    ASSERT_TRUE(x.allFinite());
    EXPECT_TRUE(allEntriesFinite(x)) << n;
    for (int i = 0; i < n; ++i)
      for (double b : bad) {
        Vector y = x;
        y(i) = b;
        EXPECT_FALSE(allEntriesFinite(y)) << n << " " << i << " " << b;
        EXPECT_EQ(allEntriesFinite(y), y.allFinite());
      }
  }
}

TEST(FiniteSum, ExactOverVectorsAndScalarsTogether) {
  const double big = std::numeric_limits<double>::max();
  Vector a(3), b(2);
  a << big, big, -0.0;
  b << big, std::numeric_limits<double>::denorm_min();
  EXPECT_TRUE(allEntriesFinite(a, b, big));
  EXPECT_TRUE(allEntriesFinite(Vector(), 0.0));
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    for (int i = 0; i < 6; ++i) {
      Vector x = a, y = b;
      double s = 1.0;
      if (i < 3)
        x[i] = bad;
      else if (i < 5)
        y[i - 3] = bad;
      else
        s = bad;
      EXPECT_FALSE(allEntriesFinite(x, y, s)) << bad << " at " << i;
    }
  }
  const Eigen::Vector2d fixed(1.0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(allEntriesFinite(fixed));
  EXPECT_TRUE(allEntriesFinite(fixed.head<1>()));
}

}  // namespace
}  // namespace apfc
