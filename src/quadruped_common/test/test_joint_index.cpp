#include "quadruped_common/joint_index.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace quadruped_common
{
namespace
{
TEST(JointIndex, MapsAnyOrderAndGathers)
{
  JointIndex index({"a", "b", "c"});
  EXPECT_TRUE(index.update({"c", "x", "a", "b"}));
  EXPECT_EQ(index[0], 2);
  EXPECT_EQ(index[1], 3);
  EXPECT_EQ(index[2], 0);
  EXPECT_EQ(index.unknown(), 1u);
  std::vector<double> out;
  EXPECT_TRUE(index.gather({30.0, 99.0, 10.0, 20.0}, out));
  EXPECT_EQ(out, (std::vector<double>{10.0, 20.0, 30.0}));
}

TEST(JointIndex, MissingJointsKeepThePreviousValue)
{
  JointIndex index({"a", "b"});
  EXPECT_FALSE(index.update({"b"}));
  EXPECT_EQ(index.missing(), 1u);
  EXPECT_EQ(index[0], -1);
  std::vector<double> out = {7.0, 8.0};
  EXPECT_FALSE(index.gather({5.0}, out));
  EXPECT_EQ(out, (std::vector<double>{7.0, 5.0}));
}

TEST(JointIndex, ShortValueArrayIsIncomplete)
{
  JointIndex index({"a", "b"});
  ASSERT_TRUE(index.update({"a", "b"}));
  std::vector<double> out;
  EXPECT_FALSE(index.gather({1.0}, out));
  EXPECT_EQ(out, (std::vector<double>{1.0, 0.0}));
}

TEST(JointIndex, RebuildsWhenTheNamesChange)
{
  JointIndex index({"a", "b"});
  ASSERT_TRUE(index.update({"a", "b"}));
  EXPECT_EQ(index[0], 0);
  ASSERT_TRUE(index.update({"b", "a"}));
  EXPECT_EQ(index[0], 1);
  EXPECT_FALSE(index.update({"a", "a"}));  // repeated name: b missing, one entry unused
  EXPECT_EQ(index.missing(), 1u);
  EXPECT_EQ(index.unknown(), 1u);
}
}  // namespace
}  // namespace quadruped_common
