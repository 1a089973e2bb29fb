// ForceSchedule: lambda_d steps at the given instants on top of an unchanged motion.
#include "apfc/trajectory/force_schedule.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace apfc {
namespace {

// q_d(t) = t in every joint
class Ramp final : public ReferenceGenerator {
 public:
  Status evaluate(double t, Reference& ref) noexcept override {
    ref.q.setConstant(t);
    ref.qd.setOnes();
    ref.qdd.setZero();
    return Status::Ok;
  }
};

Vector v1(double x) { return Vector::Constant(1, x); }

TEST(ForceSchedule, StepsAtTheGivenInstantsAndLeavesTheMotion) {
  ForceSchedule s(std::make_unique<Ramp>(), v1(6.0), {{8.0, v1(-3.0)}, {9.0, v1(6.5)}});
  Reference ref(2, 1, 0);
  const double ts[] = {0.0, 7.999, 8.0, 8.5, 8.999, 9.0, 100.0};
  const double want[] = {6.0, 6.0, -3.0, -3.0, -3.0, 6.5, 6.5};
  for (int k = 0; k < 7; ++k) {
    ASSERT_EQ(s.evaluate(ts[k], ref), Status::Ok);
    EXPECT_EQ(ref.lambda_d[0], want[k]) << "t = " << ts[k];
    EXPECT_EQ(ref.q[1], ts[k]);
  }
}

TEST(ForceSchedule, RefusesUnsortedStepsAndWrongSizes) {
  EXPECT_THROW(ForceSchedule(std::make_unique<Ramp>(), v1(1.0), {{2.0, v1(0)}, {1.0, v1(0)}}),
               std::invalid_argument);
  EXPECT_THROW(ForceSchedule(std::make_unique<Ramp>(), v1(1.0), {{2.0, Vector::Zero(2)}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace apfc
