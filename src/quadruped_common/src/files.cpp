#include "quadruped_common/files.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace quadruped_common
{
std::string readTextFile(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace quadruped_common
