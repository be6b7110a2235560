#include "quadruped_dynamixel/bus_emulator.h"

#include "quadruped_dynamixel/xm430.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace quadruped_dynamixel
{
using namespace protocol;

namespace
{
void put(std::vector<std::uint8_t>& t, std::uint16_t a, std::uint32_t v, int n)
{
  for (int i = 0; i < n; ++i)
    t[a + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint32_t get(const std::vector<std::uint8_t>& t, std::uint16_t a, int n)
{
  std::uint32_t v = 0;
  for (int i = 0; i < n; ++i)
    v |= static_cast<std::uint32_t>(t[a + i]) << (8 * i);
  return v;
}
std::int32_t ticksOf(double rad)
{
  return xm430::kCentreTicks + static_cast<std::int32_t>(std::lround(rad * xm430::kTicksPerRad));
}
}  // namespace

BusEmulator::BusEmulator(const EmulatorOptions& options, std::unique_ptr<ServoMotionModel> model)
  : options_(options), model_(std::move(model)), rng_(options.seed)
{
  if (!model_)
    throw std::invalid_argument("BusEmulator: no motion model");
  const int baud_reg = xm430::registerFromBaud(options.baud);
  if (baud_reg < 0)
    throw std::invalid_argument("BusEmulator: baud " + std::to_string(options.baud) + " is not an XM430 rate");
  for (std::size_t i = 0; i < options.ids.size(); ++i)
  {
    Servo s;
    s.index = static_cast<int>(i);
    s.table.assign(xm430::kControlTableSize, 0);
    put(s.table, xm430::kModelNumber, xm430::kModelNumberW210, 2);
    s.table[xm430::kFirmwareVersion] = 46;  // >= 45: Fast Sync Read supported
    s.table[xm430::kId] = static_cast<std::uint8_t>(options.ids[i]);
    s.table[xm430::kBaudRate] = static_cast<std::uint8_t>(baud_reg);
    s.table[xm430::kReturnDelayTime] = static_cast<std::uint8_t>(options.return_delay_units);
    s.table[xm430::kOperatingMode] = xm430::kOperatingModePosition;
    put(s.table, 31, 80, 1);    // Temperature Limit
    put(s.table, 32, 160, 2);   // Max Voltage Limit
    put(s.table, 34, 95, 2);    // Min Voltage Limit
    put(s.table, 48, 4095, 4);  // Max Position Limit
    put(s.table, 52, 0, 4);     // Min Position Limit
    put(s.table, xm430::kPositionPGain, 800, 2);
    s.table[xm430::kPresentTemperature] = static_cast<std::uint8_t>(std::clamp(options.temperature, 0.0, 255.0));
    servos_.push_back(std::move(s));
  }
  inputs_.resize(servos_.size());
  outputs_.resize(servos_.size());
  model_->reset(outputs_);
  for (auto& s : servos_)
  {
    inputs_[s.index].goal = outputs_[s.index].position;
    put(s.table, xm430::kGoalPosition, static_cast<std::uint32_t>(ticksOf(outputs_[s.index].position)), 4);
    syncPresent(s);
  }
}

BusEmulator::Servo* BusEmulator::find(int id)
{
  for (auto& s : servos_)
    if (s.id() == id)
      return &s;
  return nullptr;
}

const BusEmulator::Servo& BusEmulator::at(int id) const
{
  for (const auto& s : servos_)
    if (s.id() == id)
      return s;
  throw std::out_of_range("emulator: no servo with ID " + std::to_string(id));
}

double BusEmulator::wire(std::size_t bytes) const
{
  const int baud = line_baud_ > 0 ? line_baud_ : options_.baud;
  return 10.0 * static_cast<double>(bytes) / baud;
}

bool BusEmulator::hears(const Servo& s) const
{
  return line_baud_ <= 0 || xm430::baudFromRegister(s.table[xm430::kBaudRate]) == line_baud_;
}

void BusEmulator::syncPresent(Servo& s)
{
  const ServoOutput& o = outputs_[s.index];
  const auto cur = static_cast<std::int16_t>(std::lround(o.current / xm430::kAmpsPerCurrentUnit));
  const auto vel = static_cast<std::int32_t>(std::lround(o.velocity / xm430::kRadPerSecPerVelUnit));
  put(s.table, xm430::kPresentCurrent, static_cast<std::uint16_t>(cur), 2);
  put(s.table, xm430::kPresentVelocity, static_cast<std::uint32_t>(vel), 4);
  put(s.table, xm430::kPresentPosition, static_cast<std::uint32_t>(ticksOf(o.position)), 4);
  put(s.table, xm430::kPresentInputVoltage, static_cast<std::uint32_t>(std::lround(options_.voltage * 10.0)), 2);
}

void BusEmulator::advance(double t)
{
  if (!model_started_)
  {
    model_time_ = t;
    model_started_ = true;
  }
  while (model_time_ + options_.tick <= t)
  {
    model_->step(options_.tick, inputs_, outputs_);
    model_time_ += options_.tick;
  }
}

void BusEmulator::receive(const std::uint8_t* data, std::size_t n, double t, int line_baud)
{
  line_baud_ = line_baud;
  parser_.feed(data, n);
  const std::uint64_t bad_before = parser_.counters().crc_errors;
  while (parser_.next(packet_))
  {
    if (packet_.instruction == kStatus)
      continue;  // another master's traffic; not ours to answer
    bool anyone = false;
    for (const auto& s : servos_)
      anyone = anyone || hears(s);
    if (!anyone)
    {
      ++counters_.wrong_baud;
      continue;
    }
    ++counters_.requests;
    // The request goes out once the bus is free (e.g. after the previous Sync Write) and reaches the servos one
    // wire time later.
    cursor_ = std::max(cursor_, t) + wire(packet_.payload.size() + 10);
    advance(t);
    handle(packet_, t);
  }
  counters_.bad_packets += parser_.counters().crc_errors - bad_before;
}

std::uint8_t BusEmulator::errorByte(const Servo& s, std::uint8_t number) const
{
  return static_cast<std::uint8_t>(number | (s.table[xm430::kHardwareErrorStatus] ? kAlertBit : 0));
}

bool BusEmulator::readable(std::uint16_t address, std::uint16_t length) const
{
  return length > 0 && static_cast<std::size_t>(address) + length <= xm430::kControlTableSize;
}

std::uint8_t BusEmulator::writeRegisters(Servo& s, std::uint16_t address, const std::uint8_t* data, std::size_t n)
{
  if (n == 0 || address + n > xm430::kControlTableSize)
    return 0x07;  // access error
  const bool torque = s.table[xm430::kTorqueEnable] != 0;
  if (address < xm430::kTorqueEnable && torque)
    return 0x07;  // EEPROM is locked while the torque is on
  if (address <= xm430::kId && address + n > xm430::kId && data[xm430::kId - address] > 252)
    return 0x04;
  if (address <= xm430::kBaudRate && address + n > xm430::kBaudRate && data[xm430::kBaudRate - address] > 7)
    return 0x04;
  if (address <= xm430::kGoalPosition && address + n >= xm430::kGoalPosition + 4u)
  {
    std::uint32_t g = 0;
    for (int i = 0; i < 4; ++i)
      g |= static_cast<std::uint32_t>(data[xm430::kGoalPosition - address + i]) << (8 * i);
    const auto gi = static_cast<std::int32_t>(g);
    if (gi < static_cast<std::int32_t>(get(s.table, 52, 4)) || gi > static_cast<std::int32_t>(get(s.table, 48, 4)))
      return 0x06;  // data limit error: outside Min/Max Position Limit
  }
  if (address <= xm430::kTorqueEnable && address + n > xm430::kTorqueEnable && data[xm430::kTorqueEnable - address] &&
      s.table[xm430::kHardwareErrorStatus])
    return 0x01;  // a servo in hardware-error shutdown refuses torque until rebooted
  std::copy(data, data + n, s.table.begin() + address);
  ServoInput& in = inputs_[s.index];
  in.torque_enabled = s.table[xm430::kTorqueEnable] != 0;
  in.goal =
      (static_cast<std::int32_t>(get(s.table, xm430::kGoalPosition, 4)) - xm430::kCentreTicks) / xm430::kTicksPerRad;
  in.profile_velocity = get(s.table, xm430::kProfileVelocity, 4) * xm430::kRadPerSecPerVelUnit;
  return 0;
}

void BusEmulator::queue(std::vector<std::uint8_t> bytes, bool corrupt, bool late)
{
  if (corrupt && !bytes.empty())
  {
    std::uniform_int_distribution<std::size_t> pick(4, bytes.size() - 1);
    bytes[pick(rng_)] ^= 0x5A;
    ++counters_.corrupted;
  }
  const double start = cursor_;
  const double end = start + wire(bytes.size());
  cursor_ = end;
  double when = end;
  if (options_.usb_latency_timer > 0.0)
  {
    // FTDI: a full USB packet leaves at once, a partial one when the latency timer expires.
    const std::size_t tail = bytes.size() % options_.usb_packet;
    if (tail != 0)
      when = std::max(end, end - wire(tail) + options_.usb_latency_timer);
  }
  if (late)
  {
    when += faults_.late_by;
    ++counters_.delayed;
  }
  Chunk c{when, std::move(bytes)};
  auto it = std::upper_bound(out_.begin(), out_.end(), c.when, [](double w, const Chunk& k) {
    return w < k.when;
  });
  out_.insert(it, std::move(c));
  ++counters_.replies;
}

void BusEmulator::reply(Servo& s, const std::uint8_t* params, std::size_t n, std::uint8_t error)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (s.silent)
  {
    ++counters_.silent;
    return;
  }
  if (faults_.drop > 0 && u(rng_) < faults_.drop)
  {
    ++counters_.dropped;
    return;
  }
  cursor_ += 2e-6 * s.table[xm430::kReturnDelayTime];
  std::vector<std::uint8_t> bytes;
  buildStatus(s.id(), error, params, n, bytes);
  const bool corrupt = faults_.corrupt > 0 && u(rng_) < faults_.corrupt;
  const bool late = faults_.late > 0 && u(rng_) < faults_.late;
  queue(std::move(bytes), corrupt, late);
}

void BusEmulator::handle(const Packet& p, double /*t*/)
{
  const std::vector<std::uint8_t>& a = p.payload;
  const bool broadcast = p.id == kBroadcastId;
  std::vector<std::uint8_t> data;
  auto unicast = [&]() -> Servo* {
    Servo* s = find(p.id);
    return (s && hears(*s)) ? s : nullptr;
  };
  switch (p.instruction)
  {
    case kPing:
    {
      std::vector<Servo*> who;
      if (broadcast)
      {
        for (auto& s : servos_)
          if (hears(s))
            who.push_back(&s);
        std::sort(who.begin(), who.end(), [](const Servo* x, const Servo* y) {
          return x->id() < y->id();
        });
      }
      else if (Servo* s = unicast())
        who.push_back(s);
      for (Servo* s : who)
      {
        const std::uint8_t params[3] = {s->table[0], s->table[1], s->table[xm430::kFirmwareVersion]};
        reply(*s, params, 3, errorByte(*s, 0));
      }
      break;
    }
    case kRead:
    {
      Servo* s = unicast();
      if (!s)
        break;
      if (a.size() != 4)
      {
        reply(*s, nullptr, 0, errorByte(*s, 0x05));
        break;
      }
      const std::uint16_t addr = getU16(a.data()), len = getU16(a.data() + 2);
      syncPresent(*s);
      if (!readable(addr, len))
        reply(*s, nullptr, 0, errorByte(*s, 0x07));
      else
        reply(*s, s->table.data() + addr, len, errorByte(*s, 0));
      break;
    }
    case kWrite:
    {
      if (a.size() < 3)
        break;
      const std::uint16_t addr = getU16(a.data());
      if (broadcast)
      {
        for (auto& s : servos_)
          if (hears(s))
            writeRegisters(s, addr, a.data() + 2, a.size() - 2);
        break;
      }
      Servo* s = unicast();
      if (!s)
        break;
      const std::uint8_t err = writeRegisters(*s, addr, a.data() + 2, a.size() - 2);
      // The status goes out at the old ID/baud; the new ones apply to the next packet.
      const std::uint8_t id_now = s->table[xm430::kId];
      std::vector<std::uint8_t> bytes;
      if (!s->silent)
      {
        cursor_ += 2e-6 * s->table[xm430::kReturnDelayTime];
        buildStatus(p.id, errorByte(*s, err), nullptr, 0, bytes);
        queue(std::move(bytes), false, false);
      }
      (void)id_now;
      break;
    }
    case kReboot:
    {
      Servo* s = broadcast ? nullptr : unicast();
      if (!s)
        break;
      reply(*s, nullptr, 0, 0);
      s->table[xm430::kHardwareErrorStatus] = 0;
      s->table[xm430::kTorqueEnable] = 0;
      inputs_[s->index].torque_enabled = false;
      break;
    }
    case kSyncWrite:
    {
      if (a.size() < 4)
        break;
      const std::uint16_t addr = getU16(a.data()), len = getU16(a.data() + 2);
      ++counters_.sync_writes;
      for (std::size_t k = 4; len > 0 && k + 1 + len <= a.size(); k += 1 + len)
        if (Servo* s = find(a[k]); s && hears(*s))
          writeRegisters(*s, addr, a.data() + k + 1, len);
      break;
    }
    case kSyncRead:
    case kFastSyncRead:
    {
      if (a.size() < 5)
        break;
      const std::uint16_t addr = getU16(a.data()), len = getU16(a.data() + 2);
      if (!readable(addr, len))
        break;
      if (p.instruction == kSyncRead)
      {
        for (std::size_t k = 4; k < a.size(); ++k)
          if (Servo* s = find(a[k]); s && hears(*s))
          {
            syncPresent(*s);
            reply(*s, s->table.data() + addr, len, errorByte(*s, 0));
          }
        break;
      }
      // Fast Sync Read: one packet, each servo appends ERR ID DATA CRC (the running CRC of the packet).
      const std::size_t count = a.size() - 4;
      std::vector<std::uint8_t> pkt = {0xFF, 0xFF, 0xFD, 0x00, kBroadcastId, 0, 0, kStatus};
      const std::size_t length_field = 1 + count * (len + 4u);
      pkt[5] = static_cast<std::uint8_t>(length_field);
      pkt[6] = static_cast<std::uint8_t>(length_field >> 8);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      bool corrupt = false, broken = false;
      for (std::size_t k = 4; k < a.size(); ++k)
      {
        Servo* s = find(a[k]);
        if (!s || !hears(*s) || s->silent || (faults_.drop > 0 && u(rng_) < faults_.drop))
        {
          // The chain stops here: the host gets a truncated packet and times out.
          if (s && s->silent)
            ++counters_.silent;
          else
            ++counters_.dropped;
          broken = true;
          break;
        }
        syncPresent(*s);
        pkt.push_back(errorByte(*s, 0));
        pkt.push_back(s->id());
        pkt.insert(pkt.end(), s->table.begin() + addr, s->table.begin() + addr + len);
        putU16(pkt, crc16(pkt.data(), pkt.size()));
        corrupt = corrupt || (faults_.corrupt > 0 && u(rng_) < faults_.corrupt);
      }
      if (!broken || pkt.size() > 8)
      {
        Servo* first = find(a[4]);
        if (first)
          cursor_ += 2e-6 * first->table[xm430::kReturnDelayTime];
        queue(std::move(pkt), corrupt, faults_.late > 0 && u(rng_) < faults_.late);
      }
      break;
    }
    case kBulkRead:
    {
      for (std::size_t k = 0; k + 5 <= a.size(); k += 5)
      {
        Servo* s = find(a[k]);
        if (!s || !hears(*s))
          continue;
        const std::uint16_t addr = getU16(a.data() + k + 1), len = getU16(a.data() + k + 3);
        syncPresent(*s);
        if (readable(addr, len))
          reply(*s, s->table.data() + addr, len, errorByte(*s, 0));
      }
      break;
    }
    default:
      if (Servo* s = broadcast ? nullptr : unicast())
        reply(*s, nullptr, 0, errorByte(*s, 0x02));
      break;
  }
}

double BusEmulator::takeOutput(double t, std::vector<std::uint8_t>& out)
{
  while (!out_.empty() && out_.front().when <= t)
  {
    out.insert(out.end(), out_.front().bytes.begin(), out_.front().bytes.end());
    out_.pop_front();
  }
  if (out_.empty())
    return std::numeric_limits<double>::infinity();
  return out_.front().when;
}

void BusEmulator::setFaults(const EmulatorFaults& f)
{
  faults_ = f;
}

void BusEmulator::setSilent(int id, bool silent)
{
  const_cast<Servo&>(at(id)).silent = silent;
}

void BusEmulator::setHardwareError(int id, std::uint8_t bits)
{
  Servo& s = const_cast<Servo&>(at(id));
  s.table[xm430::kHardwareErrorStatus] = bits;
  if (bits)
  {
    // Hardware error shutdown (Shutdown register default): torque off.
    s.table[xm430::kTorqueEnable] = 0;
    inputs_[s.index].torque_enabled = false;
  }
}

void BusEmulator::setVoltage(double volts)
{
  options_.voltage = volts;
}

void BusEmulator::setTemperature(int id, double celsius)
{
  Servo& s = const_cast<Servo&>(at(id));
  s.table[xm430::kPresentTemperature] = static_cast<std::uint8_t>(std::clamp(celsius, 0.0, 255.0));
}

bool BusEmulator::torqueEnabled(int id) const
{
  return at(id).table[xm430::kTorqueEnable] != 0;
}

double BusEmulator::goalPosition(int id) const
{
  return inputs_[at(id).index].goal;
}

double BusEmulator::presentPosition(int id) const
{
  return outputs_[at(id).index].position;
}

std::uint32_t BusEmulator::profileVelocity(int id) const
{
  return get(at(id).table, xm430::kProfileVelocity, 4);
}

std::uint8_t BusEmulator::reg1(int id, std::uint16_t address) const
{
  return at(id).table.at(address);
}

std::vector<int> BusEmulator::ids() const
{
  std::vector<int> r;
  for (const auto& s : servos_)
    r.push_back(s.id());
  return r;
}

int BusEmulator::baudOf(int id) const
{
  return xm430::baudFromRegister(at(id).table[xm430::kBaudRate]);
}
}  // namespace quadruped_dynamixel
