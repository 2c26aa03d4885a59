#include "drivers/motor/motor_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace cosmik::can {
namespace {

struct Expected {
  MotorModel model;
  double p, v, t;
  MotorFamily family;
};

TEST(MotorModel, FactoryRangesMatchTheDatasheets) {
  for (const Expected& e : {Expected{MotorModel::kAk80_9, 12.5, 50, 18, MotorFamily::kCubeMars},
                            Expected{MotorModel::kAk70_10, 12.5, 50, 25, MotorFamily::kCubeMars},
                            Expected{MotorModel::kDm4310, 12.5, 30, 10, MotorFamily::kDamiao},
                            Expected{MotorModel::kDm4340, 12.5, 10, 28, MotorFamily::kDamiao},
                            Expected{MotorModel::kDm8009, 12.5, 45, 54, MotorFamily::kDamiao}}) {
    const MotorRanges r = rangesFor(e.model);
    EXPECT_TRUE(isValid(r)) << toString(e.model);
    EXPECT_EQ(r.p_min_rad, -e.p);
    EXPECT_EQ(r.p_max_rad, e.p);
    EXPECT_EQ(r.v_min_rad_s, -e.v);
    EXPECT_EQ(r.v_max_rad_s, e.v);
    EXPECT_EQ(r.t_min_nm, -e.t);
    EXPECT_EQ(r.t_max_nm, e.t);
    EXPECT_EQ(r.kp_min, 0.0);
    EXPECT_EQ(r.kp_max, 500.0);
    EXPECT_EQ(r.kd_min, 0.0);
    EXPECT_EQ(r.kd_max, 5.0);
    EXPECT_EQ(familyOf(e.model), e.family);
  }
}

TEST(MotorModel, CustomRangesAreValidated) {
  MotorRanges r = symmetricRanges(3.14, 20.0, 7.0);
  EXPECT_TRUE(isValid(r));
  EXPECT_EQ(r.p_min_rad, -3.14);
  r.t_max_nm = r.t_min_nm;
  EXPECT_FALSE(isValid(r));
  r = symmetricRanges(12.5, std::numeric_limits<double>::infinity(), 1.0);
  EXPECT_FALSE(isValid(r));
  r = symmetricRanges(12.5, 10.0, 1.0);
  r.kd_max = -1.0;
  EXPECT_FALSE(isValid(r));
  r = symmetricRanges(12.5, 10.0, 1.0);
  r.p_min_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(isValid(r));
  // Finite but absurd: (max - min) * 65535 overflows, so decoded positions would be inf.
  EXPECT_TRUE(isValid(symmetricRanges(kMaxRangeMagnitude, 10.0, 1.0)));
  EXPECT_FALSE(isValid(symmetricRanges(1e304, 10.0, 1.0)));
  r = symmetricRanges(12.5, 10.0, 1.0);
  r.t_max_nm = std::nextafter(kMaxRangeMagnitude, 2 * kMaxRangeMagnitude);
  EXPECT_FALSE(isValid(r));
}

}  // namespace
}  // namespace cosmik::can
