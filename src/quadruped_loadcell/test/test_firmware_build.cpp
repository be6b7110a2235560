// The firmware build as a test: runs the plain Makefile (avr-gcc, avr-libc) from scratch into the
// build tree, then reports flash and RAM use from avr-size and checks they fit the ATmega328P
// (30 KiB flash left by the 2 KiB bootloader; 2 KiB SRAM, of which 512 B are kept for the stack).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>

namespace
{
std::string run(const std::string& cmd, int* status)
{
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p)
  {
    *status = -1;
    return out;
  }
  std::array<char, 512> buf;
  while (fgets(buf.data(), buf.size(), p))
    out += buf.data();
  *status = pclose(p);
  return out;
}

TEST(Firmware, BuildsWithMakefileAndFits)
{
  int status = 0;
  const std::string build = FIRMWARE_TEST_BUILD;
  run("rm -rf '" + build + "'", &status);
  // A clean environment: under `make run_tests` the parent's MAKEFLAGS (-s, jobserver) would leak in.
  const std::string log = run("env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL " + std::string(MAKE_PROGRAM) +
                                  " -C '" FIRMWARE_SRC "' BUILD='" + build + "'",
                              &status);
  ASSERT_EQ(0, status) << log;
  const std::string sizes = run(std::string(AVR_SIZE) + " -A '" + build + "/loadcell.elf'", &status);
  ASSERT_EQ(0, status) << sizes;
  std::map<std::string, long> section;
  std::istringstream in(sizes);
  std::string name;
  long size = 0, addr = 0;
  std::string line;
  while (std::getline(in, line))
  {
    std::istringstream ls(line);
    if (ls >> name >> size >> addr)
      section[name] = size;
  }
  ASSERT_GT(section[".text"], 0) << sizes;
  const long flash = section[".text"] + section[".data"];
  const long ram = section[".data"] + section[".bss"] + section[".noinit"];
  std::printf("firmware: flash %ld of 30720 bytes (%.1f %%), static RAM %ld of 2048 bytes (%.1f %%)\n", flash,
              100.0 * flash / 30720.0, ram, 100.0 * ram / 2048.0);
  RecordProperty("flash_bytes", static_cast<int>(flash));
  RecordProperty("ram_bytes", static_cast<int>(ram));
  EXPECT_LE(flash, 30720);
  EXPECT_LE(ram, 2048 - 512);
  EXPECT_NE(std::string::npos, log.find("avr-gcc")) << "the Makefile did not compile";
}
}  // namespace
