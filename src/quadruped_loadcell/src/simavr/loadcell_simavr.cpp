// loadcell_simavr: runs the Nano firmware ELF on simavr's ATmega328P at 16 MHz with an emulated
// HX711 (hx711_part.h) on D2/D3/D4, the handle button on D5, and the UART bridged to a pseudo-terminal
// whose slave is symlinked at the path given with --pty (simavr's packaged uart_pty always uses one
// fixed path). Like the real Nano's DTR auto-reset, the AVR starts (and restarts) when the port is
// opened. Pacing: --speed 1 runs at real time (default), 0 as fast as the host allows.
//
//   loadcell_simavr --pty LINK --profile FILE --scale N_PER_COUNT [--offset COUNTS] [--sign 1|-1]
//                   [--elf FIRMWARE] [--speed FACTOR]
// Profile: one conversion per line, "force_N [button]" (button 1 = held), '#' starts a comment.
// Forces become counts with the calibration given (rounded: within one count).
#include "hx711_part.h"

#include <avr_ioport.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_io.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace
{
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int)
{
  g_stop = 1;
}

struct Options
{
  std::string elf = FIRMWARE_ELF;
  std::string pty, profile;
  double scale = std::nan(""), offset = 0.0, speed = 1.0;
  int sign = 1;
};

Options parse(int argc, char** argv)
{
  Options o;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a.rfind("__", 0) == 0)
      continue;  // roslaunch remappings (__name:=, __log:=)
    if (i + 1 >= argc)
      throw std::invalid_argument("missing value after " + a);
    const std::string v = argv[++i];
    if (a == "--elf")
      o.elf = v;
    else if (a == "--pty")
      o.pty = v;
    else if (a == "--profile")
      o.profile = v;
    else if (a == "--scale")
      o.scale = std::stod(v);
    else if (a == "--offset")
      o.offset = std::stod(v);
    else if (a == "--sign")
      o.sign = std::stoi(v);
    else if (a == "--speed")
      o.speed = std::stod(v);
    else
      throw std::invalid_argument("unknown option " + a);
  }
  if (o.pty.empty() || o.profile.empty())
    throw std::invalid_argument("--pty and --profile are required");
  if (!(std::isfinite(o.scale) && o.scale > 0.0) || !std::isfinite(o.offset) || (o.sign != 1 && o.sign != -1) ||
      !(std::isfinite(o.speed) && o.speed >= 0.0))
    throw std::invalid_argument("--scale must be > 0, --offset finite, --sign +1/-1, --speed >= 0");
  return o;
}

struct Profile
{
  std::vector<std::int32_t> counts;
  std::vector<bool> button;
};

Profile loadProfile(const Options& o)
{
  std::ifstream in(o.profile);
  if (!in)
    throw std::runtime_error("cannot read profile " + o.profile);
  Profile p;
  std::string line;
  while (std::getline(in, line))
  {
    line = line.substr(0, line.find('#'));
    std::istringstream ss(line);
    double f;
    if (!(ss >> f))
      continue;
    int b = 0;
    ss >> b;
    if (!std::isfinite(f))
      throw std::runtime_error("profile: non-finite force");
    p.counts.push_back(static_cast<std::int32_t>(std::lround(o.offset + f / (o.sign * o.scale))));
    p.button.push_back(b != 0);
  }
  if (p.counts.empty())
    throw std::runtime_error("profile " + o.profile + " has no samples");
  return p;
}

struct Uart
{
  int master = -1;
  std::string out;  // bytes from the AVR not yet written to the pty
  std::uint64_t bytes_out = 0, bytes_in = 0;
};

void onUartOutput(avr_irq_t*, std::uint32_t value, void* param)
{
  auto* u = static_cast<Uart*>(param);
  if (u->out.size() < (1u << 16))
    u->out.push_back(static_cast<char>(value & 0xFF));
}

// The slave side is open (by the bridge) when the master does not report a hang-up.
bool slaveOpen(int master)
{
  pollfd p{master, POLLIN, 0};
  ::poll(&p, 1, 0);
  return !(p.revents & POLLHUP);
}

int run(const Options& o)
{
  const Profile profile = loadProfile(o);
  elf_firmware_t fw;
  std::memset(&fw, 0, sizeof(fw));
  if (elf_read_firmware(o.elf.c_str(), &fw) != 0)
    throw std::runtime_error("cannot load firmware " + o.elf);
  std::strncpy(fw.mmcu, "atmega328p", sizeof(fw.mmcu) - 1);
  fw.frequency = 16000000;
  avr_t* avr = avr_make_mcu_by_name(fw.mmcu);
  if (!avr)
    throw std::runtime_error("simavr has no atmega328p core");
  avr_init(avr);
  avr_load_firmware(avr, &fw);
  avr->frequency = fw.frequency;

  quadruped_loadcell::ExternalPins pins(avr, 'D');
  quadruped_loadcell::Hx711Part hx(avr, &pins, 'D', 2, 3, 4);
  std::vector<std::int32_t> counts = profile.counts;
  hx.setProfile(counts);
  bool button = false;
  pins.drive(5, true);  // released: the switch is open, the pull-up holds D5 high

  Uart uart;
  std::uint32_t flags = 0;
  avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~AVR_UART_FLAG_STDIO;  // bytes go to the pty only
  avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), onUartOutput, &uart);
  avr_irq_t* uart_in = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);

  int slave = -1;
  char name[256] = {};
  if (openpty(&uart.master, &slave, name, nullptr, nullptr) != 0)
    throw std::runtime_error(std::string("openpty: ") + std::strerror(errno));
  termios tio;
  tcgetattr(slave, &tio);
  cfmakeraw(&tio);
  tcsetattr(slave, TCSANOW, &tio);
  ::close(slave);  // from now on a hang-up on the master means: nobody has the port open
  fcntl(uart.master, F_SETFL, fcntl(uart.master, F_GETFL) | O_NONBLOCK);
  ::unlink(o.pty.c_str());
  if (::symlink(name, o.pty.c_str()) != 0)
    throw std::runtime_error("symlink " + o.pty + ": " + std::strerror(errno));
  std::printf("loadcell_simavr: %s -> %s, %zu conversions, firmware %s\n", o.pty.c_str(), name, counts.size(),
              o.elf.c_str());
  std::fflush(stdout);

  bool open = false, reported = false;
  std::uint64_t opens = 0;
  auto t0 = std::chrono::steady_clock::now();
  avr_cycle_count_t c0 = avr->cycle;
  while (!g_stop)
  {
    if (!slaveOpen(uart.master))
    {
      if (open)
        std::printf("loadcell_simavr: port closed\n");
      open = false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    if (!open)
    {
      // Opening the port resets the Nano (DTR auto-reset): the firmware boots, the HX711 goes on.
      open = true;
      ++opens;
      std::printf("loadcell_simavr: port opened (%llu)\n", static_cast<unsigned long long>(opens));
      std::fflush(stdout);
      if (opens > 1)
        avr_reset(avr);
      hx.start();
      uart.out.clear();
      t0 = std::chrono::steady_clock::now();
      c0 = avr->cycle;
    }
    for (int k = 0; k < 4000; ++k)
    {
      const int state = avr_run(avr);
      if (state == cpu_Done || state == cpu_Crashed)
        throw std::runtime_error("the firmware stopped (state " + std::to_string(state) + ")");
    }
    const std::size_t served = hx.served();
    if (served > 0 && profile.button[served - 1] != button)
    {
      button = profile.button[served - 1];
      pins.drive(5, !button);  // pressed shorts D5 to GND
    }
    std::uint8_t in[64];
    const ssize_t n = ::read(uart.master, in, sizeof(in));
    for (ssize_t i = 0; i < n; ++i)
      avr_raise_irq(uart_in, in[i]);
    if (n > 0)
      uart.bytes_in += static_cast<std::uint64_t>(n);
    if (!uart.out.empty())
    {
      const ssize_t w = ::write(uart.master, uart.out.data(), uart.out.size());
      if (w > 0)
      {
        uart.out.erase(0, static_cast<std::size_t>(w));
        uart.bytes_out += static_cast<std::uint64_t>(w);
      }
    }
    if (hx.finished() && !reported)
    {
      reported = true;
      std::printf("loadcell_simavr: profile done: %zu served, %zu overwritten, %zu power-downs, %llu bytes out\n",
                  hx.served(), hx.overwritten(), hx.powerDowns(), static_cast<unsigned long long>(uart.bytes_out));
      std::fflush(stdout);
    }
    if (o.speed > 0.0)
    {
      const double sim_s = static_cast<double>(avr->cycle - c0) / avr->frequency / o.speed;
      const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (sim_s > wall_s)
        std::this_thread::sleep_for(std::chrono::duration<double>(sim_s - wall_s));
    }
  }
  ::unlink(o.pty.c_str());
  std::printf("loadcell_simavr: stopped: %zu served, %zu overwritten, %zu power-downs, %llu bytes in\n", hx.served(),
              hx.overwritten(), hx.powerDowns(), static_cast<unsigned long long>(uart.bytes_in));
  avr_terminate(avr);
  return 0;
}
}  // namespace

int main(int argc, char** argv)
{
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try
  {
    return run(parse(argc, argv));
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "loadcell_simavr: %s\n", e.what());
    return 1;
  }
}
