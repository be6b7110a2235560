// Whole-file reads for tools, benchmarks and tests (a URDF, a YAML): one place for the error message.
#pragma once

#include <string>

namespace quadruped_common
{
// The contents of the file at `path`; throws std::runtime_error naming the path if it cannot be read.
std::string readTextFile(const std::string& path);
}  // namespace quadruped_common
