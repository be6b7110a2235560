#include "quadruped_common/validate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace quadruped_common
{
namespace
{
std::string messageOf(void (*check)(double, const std::string&), double v)
{
  try
  {
    check(v, "gait/period");
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  return "";
}

TEST(Validate, AcceptsValidValues)
{
  EXPECT_NO_THROW(requireFinite(-1.0, "x"));
  EXPECT_NO_THROW(requirePositive(1e-9, "x"));
  EXPECT_NO_THROW(requireNonNegative(0.0, "x"));
  EXPECT_NO_THROW(requireInRange(0.6, 0.0, 1.0, "x"));
  EXPECT_NO_THROW(requireInRange(1.0, 0.0, 1.0, "x"));
  EXPECT_NO_THROW(requireAtLeast(1, 1, "x"));
}

TEST(Validate, RejectsWithTheParameterNameAndValue)
{
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(messageOf(requireFinite, NAN).find("gait/period"), std::string::npos);
  EXPECT_NE(messageOf(requirePositive, 0.0).find("> 0"), std::string::npos);
  EXPECT_NE(messageOf(requirePositive, -2.5).find("-2.5"), std::string::npos);
  EXPECT_NE(messageOf(requireNonNegative, -1.0).find(">= 0"), std::string::npos);
  EXPECT_NE(messageOf(requireNonNegative, inf).find("finite"), std::string::npos);
  EXPECT_THROW(requireInRange(1.01, 0.0, 1.0, "beta"), std::invalid_argument);
  EXPECT_THROW(requireInRange(NAN, 0.0, 1.0, "beta"), std::invalid_argument);
  EXPECT_THROW(requireAtLeast(0, 1, "substeps"), std::invalid_argument);
}
}  // namespace
}  // namespace quadruped_common
