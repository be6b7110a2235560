// Emulated HX711 for simavr: serves a scripted list of conversions (24-bit counts) on the DOUT and
// PD_SCK pins with the datasheet protocol: DOUT falls when a conversion is ready; each SCK rising
// edge shifts out one bit, MSB first; the 25th pulse raises DOUT; 25/26/27 pulses select the next
// gain (A128 / B32 / A64); SCK high for more than 60 us powers the chip down (counted; it restarts
// when SCK falls).
// The conversion period follows the RATE pin (high: 80 SPS, low: 10 SPS).
#pragma once

#include <sim_avr.h>
#include <sim_irq.h>

#include <cstdint>
#include <vector>

namespace quadruped_loadcell
{
// Input pins of one AVR port driven by an emulated device. simavr re-applies the internal pull-up
// of an input pin on every PORT write unless the pin is declared externally driven
// (AVR_IOCTL_IOPORT_SET_EXTERNAL), so each level goes through here.
class ExternalPins
{
public:
  ExternalPins(avr_t* avr, char port) : avr_(avr), port_(port)
  {
  }
  void drive(int pin, bool high);

private:
  avr_t* avr_;
  char port_;
  std::uint8_t mask_ = 0, value_ = 0;
};

class Hx711Part
{
public:
  // Ports/pins of DOUT, SCK and RATE on the AVR ('D', 2) etc.
  Hx711Part(avr_t* avr, ExternalPins* pins, char port, int dout_pin, int sck_pin, int rate_pin);
  // The conversions to serve, as counts at gain 128 (at gain 64 the chip outputs half).
  void setProfile(std::vector<std::int32_t> counts);
  // Starts converting (call after the AVR is initialised; again after an AVR reset).
  void start();
  bool finished() const
  {
    return next_ >= profile_.size() && !ready_;
  }
  std::size_t served() const
  {
    return next_;
  }
  std::size_t overwritten() const
  {
    return overwritten_;  // conversions replaced before the firmware read them
  }
  std::size_t powerDowns() const
  {
    return power_downs_;
  }

private:
  static void onSck(avr_irq_t* irq, std::uint32_t value, void* param);
  static void onRate(avr_irq_t* irq, std::uint32_t value, void* param);
  static avr_cycle_count_t onConversion(avr_t* avr, avr_cycle_count_t when, void* param);
  void setDout(bool high);
  std::uint32_t periodUs() const
  {
    return rate_80_ ? 12500u : 100000u;
  }

  avr_t* avr_;
  ExternalPins* pins_;
  int dout_pin_;
  std::vector<std::int32_t> profile_;
  std::size_t next_ = 0, overwritten_ = 0, power_downs_ = 0;
  bool ready_ = false, sck_ = false, rate_80_ = true;
  int pulses_ = 0, gain_pulses_ = 25;
  std::uint32_t word_ = 0;
  avr_cycle_count_t sck_rise_ = 0;
};
}  // namespace quadruped_loadcell
