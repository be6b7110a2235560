// Benchmark (not a test): latency from a force frame written to the pseudo-terminal to the
// /loadcell/force message that loadcell_bridge publishes for it (p50, p99). Run with
//   roslaunch quadruped_loadcell latency.launch [samples:=2000]
// It creates the pty, symlinks it at ~port (the bridge's port), writes one frame every ~period and
// matches messages to frames by value (force = ~scale * counts: the launch file gives the bridge
// scale ~scale, offset 0, sign +1).
#include "quadruped_loadcell/lc_frame.h"

#include <geometry_msgs/WrenchStamped.h>
#include <ros/ros.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

int main(int argc, char** argv)
{
  ros::init(argc, argv, "loadcell_latency_benchmark");
  ros::NodeHandle nh, pnh("~");
  std::string port;
  int samples = 2000;
  double scale = 1e-3, period = 0.0125;
  pnh.getParam("port", port);
  pnh.getParam("samples", samples);
  pnh.getParam("scale", scale);
  pnh.getParam("period", period);
  if (port.empty() || samples < 10 || !(scale > 0.0) || !(period > 0.0))
  {
    ROS_FATAL("latency_benchmark: need ~port, ~samples >= 10, ~scale > 0, ~period > 0");
    return 2;
  }
  using Clock = std::chrono::steady_clock;
  std::mutex mutex;
  std::vector<Clock::time_point> sent(static_cast<std::size_t>(samples));
  std::vector<double> latency;
  std::size_t unmatched = 0;
  ros::Subscriber sub = nh.subscribe<geometry_msgs::WrenchStamped>(
      "loadcell/force", 1000,
      [&](const geometry_msgs::WrenchStamped::ConstPtr& m) {
        const auto now = Clock::now();
        const long i = std::lround(m->wrench.force.x / scale / 100.0) - 1;
        std::lock_guard<std::mutex> lock(mutex);
        if (i < 0 || i >= samples)
        {
          ++unmatched;
          return;
        }
        latency.push_back(std::chrono::duration<double, std::micro>(now - sent[static_cast<std::size_t>(i)]).count());
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::AsyncSpinner spinner(1);
  spinner.start();

  int master = -1, slave = -1;
  char name[256] = {};
  if (openpty(&master, &slave, name, nullptr, nullptr) != 0)
  {
    ROS_FATAL("openpty: %s", std::strerror(errno));
    return 1;
  }
  termios tio;
  tcgetattr(slave, &tio);
  cfmakeraw(&tio);
  tcsetattr(slave, TCSANOW, &tio);
  ::close(slave);
  ::unlink(port.c_str());
  if (::symlink(name, port.c_str()) != 0)
  {
    ROS_FATAL("symlink %s: %s", port.c_str(), std::strerror(errno));
    return 1;
  }
  // Wait for the bridge to open the port, its grace period, and a subscriber connection.
  for (;;)
  {
    pollfd p{master, POLLIN, 0};
    ::poll(&p, 1, 0);
    if (!(p.revents & POLLHUP))
      break;
    if (!ros::ok())
      return 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  while (ros::ok() && sub.getNumPublishers() == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::seconds(1));

  std::uint8_t frame[LC_SAMPLE_FRAME];
  const auto start = Clock::now();
  for (int i = 0; i < samples && ros::ok(); ++i)
  {
    std::this_thread::sleep_until(
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period * i)));
    const lc_sample_t s{static_cast<std::uint16_t>(i), static_cast<std::uint32_t>(i * period * 1e6),
                        static_cast<std::int32_t>((i + 1) * 100), LC_FLAG_RATE_80};
    lc_encode_sample(&s, frame);
    {
      std::lock_guard<std::mutex> lock(mutex);
      sent[static_cast<std::size_t>(i)] = Clock::now();
    }
    if (::write(master, frame, sizeof(frame)) != static_cast<ssize_t>(sizeof(frame)))
      ROS_WARN("latency_benchmark: short write");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::unlink(port.c_str());
  std::lock_guard<std::mutex> lock(mutex);
  std::vector<double> l = latency;
  std::sort(l.begin(), l.end());
  if (l.empty())
  {
    std::printf("latency: no message received\n");
    return 1;
  }
  std::printf(
      "pty -> /loadcell/force latency (%zu of %d frames received, %zu unmatched): p50 %.0f us, p99 %.0f us, "
      "max %.0f us\n",
      l.size(), samples, unmatched, l[l.size() / 2], l[l.size() * 99 / 100], l.back());
  std::fflush(stdout);
  ros::shutdown();
  return 0;
}
