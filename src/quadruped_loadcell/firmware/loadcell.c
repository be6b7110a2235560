/* Load-cell firmware: Arduino Nano (ATmega328P, 16 MHz) + HX711, framed raw samples at 115200 baud.
 *
 * Wiring (README.md "Wiring"):
 *   D2 (PD2)  <- HX711 DOUT   (input, pull-up: an unplugged HX711 reads "not ready")
 *   D3 (PD3)  -> HX711 PD_SCK (kept low between reads: high for > 60 us powers the HX711 down)
 *   D4 (PD4)  -> HX711 RATE   (high: 80 SPS, low: 10 SPS; lift the board's RATE-to-GND strap)
 *   D5 (PD5)  <- handle button to GND (pull-up; pressed = low = held)
 *
 * Non-blocking main loop: poll DOUT, bit-bang one conversion when it is ready (interrupts are off
 * only during each SCK high phase, about 1 us), queue the frame for the interrupt-driven UART,
 * read commands from the UART ring. No Arduino core: avr-libc only.
 */
#include "quadruped_loadcell/lc_frame.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/delay.h>

#define DOUT_BIT PD2
#define SCK_BIT PD3
#define RATE_BIT PD4
#define BUTTON_BIT PD5

#define BAUD_UBRR 16u         /* 115200 baud at 16 MHz with U2X (2.1 % error, as the Arduino core) */
#define DEBOUNCE_US 20000ul   /* button must read the same for 20 ms */
#define SETTLE_SAMPLES 4u     /* conversions flagged after a rate/gain change (datasheet: 4 periods) */
#define NOT_READY_PERIODS 3ul /* no conversion for 3 periods: send a not-ready frame */
#define PERIOD_US_80 12500ul
#define PERIOD_US_10 100000ul

/* ---- time: Timer1 at 2 MHz, overflow counted in software ---- */
static volatile uint32_t t1_overflows;

ISR(TIMER1_OVF_vect)
{
  ++t1_overflows;
}

static uint32_t micros(void)
{
  uint8_t sreg = SREG;
  uint16_t tcnt;
  uint32_t ovf;
  cli();
  tcnt = TCNT1;
  ovf = t1_overflows;
  if ((TIFR1 & _BV(TOV1)) && tcnt < 0x8000u)
    ++ovf; /* overflow pending but not yet serviced */
  SREG = sreg;
  /* 0.5 us ticks: micros = (ovf * 65536 + tcnt) / 2, wrapping at 2^32 us like the frame field */
  return (ovf << 15) + (tcnt >> 1);
}

/* ---- UART: interrupt-driven rings ---- */
#define TX_SIZE 128u /* 8 sample frames */
#define RX_SIZE 32u
static volatile uint8_t tx_buf[TX_SIZE];
static volatile uint8_t tx_head, tx_tail;
static volatile uint8_t rx_buf[RX_SIZE];
static volatile uint8_t rx_head, rx_tail;

ISR(USART_UDRE_vect)
{
  if (tx_head == tx_tail)
  {
    UCSR0B &= (uint8_t)~_BV(UDRIE0);
    return;
  }
  UDR0 = tx_buf[tx_tail];
  tx_tail = (uint8_t)((tx_tail + 1u) % TX_SIZE);
}

ISR(USART_RX_vect)
{
  const uint8_t b = UDR0;
  const uint8_t next = (uint8_t)((rx_head + 1u) % RX_SIZE);
  if (next != rx_tail)
  {
    rx_buf[rx_head] = b;
    rx_head = next;
  }
}

static uint8_t tx_free(void)
{
  return (uint8_t)((tx_tail + TX_SIZE - tx_head - 1u) % TX_SIZE);
}

/* Queues a whole frame, or nothing when the ring lacks room (the host sees the sequence gap). */
static uint8_t tx_frame(const uint8_t* data, uint8_t n)
{
  uint8_t i;
  if (tx_free() < n)
    return 0;
  for (i = 0; i < n; ++i)
  {
    tx_buf[tx_head] = data[i];
    tx_head = (uint8_t)((tx_head + 1u) % TX_SIZE);
  }
  UCSR0B |= _BV(UDRIE0);
  return 1;
}

static int rx_byte(uint8_t* b)
{
  uint8_t sreg = SREG;
  int got = 0;
  cli();
  if (rx_head != rx_tail)
  {
    *b = rx_buf[rx_tail];
    rx_tail = (uint8_t)((rx_tail + 1u) % RX_SIZE);
    got = 1;
  }
  SREG = sreg;
  return got;
}

/* ---- HX711 ---- */
static uint8_t rate_80 = 1;      /* RATE pin level */
static uint8_t gain_pulses = 25; /* 25: channel A gain 128 (next conversion), 27: A gain 64 */
static uint8_t conv_gain_64 = 0; /* gain the conversion being read was started with */
static uint8_t settle = SETTLE_SAMPLES;

static void sck_pulse_read(uint8_t* bit)
{
  uint8_t sreg = SREG;
  cli(); /* the high phase must stay far below 60 us even if an interrupt is pending */
  PORTD |= _BV(SCK_BIT);
  _delay_us(1);
  *bit = (PIND & _BV(DOUT_BIT)) ? 1u : 0u;
  PORTD &= (uint8_t)~_BV(SCK_BIT);
  SREG = sreg;
  _delay_us(1);
}

static int32_t hx711_read(void)
{
  uint32_t v = 0;
  uint8_t i, bit;
  for (i = 0; i < 24; ++i)
  {
    sck_pulse_read(&bit);
    v = (v << 1) | bit;
  }
  for (; i < gain_pulses; ++i) /* 1 or 3 more pulses select the gain of the next conversion */
    sck_pulse_read(&bit);
  if (v & 0x800000ul)
    v |= 0xFF000000ul;
  return (int32_t)v;
}

static void set_rate(uint8_t fast)
{
  rate_80 = fast ? 1u : 0u;
  if (rate_80)
    PORTD |= _BV(RATE_BIT);
  else
    PORTD &= (uint8_t)~_BV(RATE_BIT);
  settle = SETTLE_SAMPLES;
}

static void handle_command(const lc_frame_t* f)
{
  if (f->len != 1)
    return;
  if (f->type == LC_TYPE_SET_RATE && f->payload[0] <= 1u)
  {
    if (f->payload[0] != rate_80)
      set_rate(f->payload[0]);
  }
  else if (f->type == LC_TYPE_SET_GAIN && (f->payload[0] == 128u || f->payload[0] == 64u))
  {
    const uint8_t pulses = f->payload[0] == 64u ? 27u : 25u;
    if (pulses != gain_pulses)
    {
      gain_pulses = pulses;
      settle = SETTLE_SAMPLES;
    }
  }
}

int main(void)
{
  lc_decoder_t dec;
  lc_frame_t cmd;
  lc_sample_t s;
  uint8_t frame[LC_SAMPLE_FRAME];
  uint16_t seq = 0;
  uint32_t last_sample_us, button_change_us;
  uint8_t button_raw, button_state = 0, b;

  /* Pins: SCK low first (a high SCK at power-up would keep the HX711 down), RATE, pull-ups. */
  PORTD &= (uint8_t)~_BV(SCK_BIT);
  DDRD |= _BV(SCK_BIT) | _BV(RATE_BIT);
  DDRD &= (uint8_t) ~(_BV(DOUT_BIT) | _BV(BUTTON_BIT));
  PORTD |= _BV(DOUT_BIT) | _BV(BUTTON_BIT);
  set_rate(1);

  /* Timer1 normal mode, clk/8 = 2 MHz, overflow interrupt. */
  TCCR1A = 0;
  TCCR1B = _BV(CS11);
  TIMSK1 = _BV(TOIE1);

  UBRR0H = (uint8_t)(BAUD_UBRR >> 8);
  UBRR0L = (uint8_t)BAUD_UBRR;
  UCSR0A = _BV(U2X0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00); /* 8N1 */
  UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);

  lc_decoder_init(&dec);
  sei();
  last_sample_us = micros();
  button_change_us = last_sample_us;
  button_raw = (PIND & _BV(BUTTON_BIT)) ? 0u : 1u;

  for (;;)
  {
    const uint32_t now = micros();
    const uint8_t raw_now = (PIND & _BV(BUTTON_BIT)) ? 0u : 1u;
    const uint32_t period = rate_80 ? PERIOD_US_80 : PERIOD_US_10;
    uint8_t ready = 0;

    /* Debounce: the state follows the pin once it has been steady for DEBOUNCE_US. */
    if (raw_now != button_raw)
    {
      button_raw = raw_now;
      button_change_us = now;
    }
    else if (button_state != button_raw && now - button_change_us >= DEBOUNCE_US)
    {
      button_state = button_raw;
    }

    while (rx_byte(&b))
    {
      lc_decoder_put(&dec, b);
      while (lc_decoder_poll(&dec, &cmd) == LC_POLL_FRAME)
        handle_command(&cmd);
    }

    s.flags = 0;
    if (!(PIND & _BV(DOUT_BIT)))
    {
      const uint8_t gain_64 = conv_gain_64;
      s.time_us = now;
      s.raw = hx711_read();
      conv_gain_64 = gain_pulses == 27u ? 1u : 0u;
      if (s.raw == LC_RAW_MAX || s.raw == LC_RAW_MIN)
        s.flags |= LC_FLAG_SATURATED;
      if (gain_64)
        s.flags |= LC_FLAG_GAIN_64;
      if (settle > 0)
      {
        s.flags |= LC_FLAG_SETTLING;
        --settle;
      }
      ready = 1;
    }
    else if (now - last_sample_us > NOT_READY_PERIODS * period)
    {
      s.time_us = now;
      s.raw = 0;
      s.flags |= LC_FLAG_NOT_READY;
      ready = 1;
    }
    if (!ready)
      continue;
    last_sample_us = now;
    s.seq = seq;
    if (seq < LC_RESET_FRAMES)
      s.flags |= LC_FLAG_RESET;
    if (button_state)
      s.flags |= LC_FLAG_BUTTON;
    if (rate_80)
      s.flags |= LC_FLAG_RATE_80;
    ++seq; /* counted even when the frame is dropped: the host sees the gap */
    tx_frame(frame, lc_encode_sample(&s, frame));
  }
}
