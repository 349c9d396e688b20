// The shared χ² quantile (the navigation filters' gates) against tables, and its bad input.
#include <gtest/gtest.h>

#include "mvp/core/error.hpp"
#include "mvp/core/numerics.hpp"

namespace mvp {
namespace {

TEST(ChiSquare, QuantilesMatchTables) {
  EXPECT_NEAR(chi_square_quantile(1, 0.95), 3.841459, 1e-5);
  EXPECT_NEAR(chi_square_quantile(2, 0.95), 5.991465, 1e-5);
  EXPECT_NEAR(chi_square_quantile(3, 0.95), 7.814728, 1e-5);
  EXPECT_NEAR(chi_square_quantile(3, 0.999), 16.266236, 1e-5);
  EXPECT_NEAR(chi_square_quantile(3, 0.025), 0.2157953, 1e-6);
  EXPECT_THROW(chi_square_quantile(4, 0.9), InputError);
  EXPECT_THROW(chi_square_quantile(3, 1.0), InputError);
}

}  // namespace
}  // namespace mvp
