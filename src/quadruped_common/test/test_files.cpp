#include "quadruped_common/files.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

TEST(Files, ReadsAWholeFileAndNamesAMissingOne)
{
  char name[] = "/tmp/quadruped_common_test_XXXXXX";
  const int fd = mkstemp(name);
  ASSERT_GE(fd, 0);
  close(fd);
  {
    std::ofstream out(name);
    out << "line one\nline two\n";
  }
  EXPECT_EQ(quadruped_common::readTextFile(name), "line one\nline two\n");
  std::remove(name);
  try
  {
    quadruped_common::readTextFile(name);
    ADD_FAILURE() << "a missing file was read";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}
