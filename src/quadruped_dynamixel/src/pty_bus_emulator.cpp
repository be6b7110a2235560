// PtyBusEmulator: the emulator core behind a pseudo-terminal, paced by steady_clock.
#include "quadruped_dynamixel/bus_emulator.h"
#include "quadruped_dynamixel/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace quadruped_dynamixel
{
PtyBusEmulator::PtyBusEmulator(const EmulatorOptions& options, std::unique_ptr<ServoMotionModel> model,
                               const std::string& link)
  : emu_(options, std::move(model)), link_(link)
{
  char name[256];
  if (openpty(&master_, &slave_, name, nullptr, nullptr) != 0)
    throw std::runtime_error(std::string("openpty: ") + std::strerror(errno));
  slave_path_ = name;
  struct termios t;
  tcgetattr(slave_, &t);
  cfmakeraw(&t);
  tcsetattr(slave_, TCSANOW, &t);
  configureRaw(slave_, options.baud);
  fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
  if (!link_.empty())
  {
    ::unlink(link_.c_str());
    if (::symlink(slave_path_.c_str(), link_.c_str()) != 0)
    {
      const std::string err = std::strerror(errno);
      ::close(master_);
      ::close(slave_);
      throw std::runtime_error("cannot create symlink " + link_ + ": " + err);
    }
  }
  thread_ = std::thread([this] {
    run();
  });
}

PtyBusEmulator::~PtyBusEmulator()
{
  stop_ = true;
  if (thread_.joinable())
    thread_.join();
  if (!link_.empty())
    ::unlink(link_.c_str());
  ::close(master_);
  ::close(slave_);  // kept open so that the master never sees a hang-up between driver sessions
}

void PtyBusEmulator::run()
{
  const auto t0 = std::chrono::steady_clock::now();
  auto now = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::vector<std::uint8_t> out, in(4096);
  while (!stop_)
  {
    double next;
    out.clear();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      next = emu_.takeOutput(now(), out);
      emu_.advance(now());
    }
    std::size_t done = 0;
    while (done < out.size())
    {
      const ssize_t w = ::write(master_, out.data() + done, out.size() - done);
      if (w > 0)
        done += static_cast<std::size_t>(w);
      else if (w < 0 && errno != EAGAIN && errno != EINTR)
        break;
    }
    // Wake for the next reply, the next model tick (1 ms) or input, whichever is first.
    const double wait = std::isfinite(next) ? std::min(std::max(next - now(), 0.0), 0.001) : 0.001;
    struct pollfd p = {master_, POLLIN, 0};
    struct timespec ts = {0, static_cast<long>(wait * 1e9)};
    if (::ppoll(&p, 1, &ts, nullptr) > 0 && (p.revents & POLLIN))
    {
      const ssize_t r = ::read(master_, in.data(), in.size());
      if (r > 0)
      {
        const int baud = readBaud(master_);  // the slave's termios: what the driver set
        std::lock_guard<std::mutex> lock(mutex_);
        emu_.receive(in.data(), static_cast<std::size_t>(r), now(), baud);
      }
    }
  }
}
}  // namespace quadruped_dynamixel
