// The order names: one map from acc/jerk/snap to 2/3/4 and back.
#include <gtest/gtest.h>

#include "flatflight/error.hpp"
#include "flatflight/trajectory/derivative_order.hpp"

namespace flatflight::trajectory {
namespace {

TEST(DerivativeOrder, NamesRoundTrip) {
  for (int k = 2; k <= 4; ++k) EXPECT_EQ(order_from_name(order_name(k)), k);
  EXPECT_EQ(order_from_name("acc"), 2);
  EXPECT_EQ(order_from_name("acceleration"), 2);
  EXPECT_EQ(order_from_name("jerk"), 3);
  EXPECT_EQ(order_from_name("snap"), 4);
  EXPECT_EQ(order_name(3), "jerk");
  EXPECT_EQ(order_name(7), "order 7");
  EXPECT_EQ(order_words(4), "minimum snap");
  EXPECT_EQ(order_derivative(2), "acceleration");
}

TEST(DerivativeOrder, UnknownOrOutOfRangeNamesNameTheField) {
  try {
    order_from_name("pop");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "order");
    EXPECT_EQ(e.message(), "expected acc, jerk or snap, got 'pop'");
  }
  try {
    order_from_name("snap", "yaw.order", 2, 3);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "yaw.order");
    EXPECT_EQ(e.message(), "expected acc or jerk, got 'snap'");
  }
}

}  // namespace
}  // namespace flatflight::trajectory
