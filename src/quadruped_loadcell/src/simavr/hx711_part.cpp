#include "hx711_part.h"

#include <avr_ioport.h>
#include <sim_cycle_timers.h>
#include <sim_io.h>
#include <sim_time.h>

#include <cstdio>

namespace quadruped_loadcell
{
void ExternalPins::drive(int pin, bool high)
{
  mask_ = static_cast<std::uint8_t>(mask_ | (1u << pin));
  value_ = static_cast<std::uint8_t>(high ? (value_ | (1u << pin)) : (value_ & ~(1u << pin)));
  avr_ioport_external_t e;
  e.name = static_cast<unsigned long>(port_);
  e.mask = mask_;
  e.value = value_;
  avr_ioctl(avr_, AVR_IOCTL_IOPORT_SET_EXTERNAL(port_), &e);
  avr_raise_irq(avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ(port_), pin), high ? 1 : 0);
}

Hx711Part::Hx711Part(avr_t* avr, ExternalPins* pins, char port, int dout_pin, int sck_pin, int rate_pin)
  : avr_(avr), pins_(pins), dout_pin_(dout_pin)
{
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(port), sck_pin), &Hx711Part::onSck, this);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(port), rate_pin), &Hx711Part::onRate, this);
}

void Hx711Part::setProfile(std::vector<std::int32_t> counts)
{
  profile_ = std::move(counts);
  next_ = 0;
}

void Hx711Part::start()
{
  ready_ = false;
  pulses_ = 0;
  setDout(true);
  avr_cycle_timer_cancel(avr_, &Hx711Part::onConversion, this);
  avr_cycle_timer_register_usec(avr_, periodUs(), &Hx711Part::onConversion, this);
}

void Hx711Part::setDout(bool high)
{
  pins_->drive(dout_pin_, high);
}

avr_cycle_count_t Hx711Part::onConversion(avr_t* avr, avr_cycle_count_t when, void* param)
{
  auto* self = static_cast<Hx711Part*>(param);
  const avr_cycle_count_t next = when + avr_usec_to_cycles(avr, self->periodUs());
  if (self->ready_ && self->pulses_ > 0)
    return when + avr_usec_to_cycles(avr, 5);  // a read is under way: let it finish
  if (self->next_ >= self->profile_.size())
  {
    self->ready_ = false;
    self->setDout(true);
    return 0;  // script done: DOUT stays high (the firmware reports not ready)
  }
  if (self->ready_)
    ++self->overwritten_;
  std::int32_t counts = self->profile_[self->next_++];
  if (self->gain_pulses_ == 27)
    counts /= 2;  // channel A gain 64
  if (counts > 8388607)
    counts = 8388607;  // the output clamps at its limits
  if (counts < -8388608)
    counts = -8388608;
  self->word_ = static_cast<std::uint32_t>(counts) & 0xFFFFFFu;
  self->ready_ = true;
  self->pulses_ = 0;
  self->setDout(false);
  return next;
}

void Hx711Part::onSck(avr_irq_t*, std::uint32_t value, void* param)
{
  auto* self = static_cast<Hx711Part*>(param);
  const bool high = value != 0;
  if (high == self->sck_)
    return;
  self->sck_ = high;
  if (high)
  {
    self->sck_rise_ = self->avr_->cycle;
    const int n = ++self->pulses_;
    if (self->ready_ && n <= 24)
      self->setDout(((self->word_ >> (24 - n)) & 1u) != 0);  // MSB first
    if (n == 25)
    {
      self->ready_ = false;
      self->setDout(true);  // the 25th pulse pulls DOUT back high
    }
    if (n >= 25 && n <= 27)
      self->gain_pulses_ = n;  // the pulse count of this read selects the next conversion's gain
    return;
  }
  // Falling edge after a high phase over 60 us: the chip was powered down and now powers up again
  // (reset: gain 128, a fresh conversion; the one being read is lost).
  const std::uint64_t high_us = avr_cycles_to_usec(self->avr_, self->avr_->cycle - self->sck_rise_);
  if (high_us > 60)
  {
    ++self->power_downs_;
    std::fprintf(stderr, "hx711: SCK high for %llu us: powered down\n", static_cast<unsigned long long>(high_us));
    self->gain_pulses_ = 25;
    self->start();
  }
}

void Hx711Part::onRate(avr_irq_t*, std::uint32_t value, void* param)
{
  static_cast<Hx711Part*>(param)->rate_80_ = value != 0;
}
}  // namespace quadruped_loadcell
