/* Load-cell serial framing, shared by the Nano firmware (avr-gcc, C99) and the host (C++17).
 * Plain C, header only, no allocation, no libc beyond <stdint.h>/<string.h>: the same bytes are
 * compiled on both sides, and the host tests it against fixed vectors.
 *
 * Frame (every multi-byte field little-endian):
 *
 *   offset  size  field
 *   0       1     sync 0xA5
 *   1       1     sync 0x5A
 *   2       1     type (LC_TYPE_*)
 *   3       1     payload length N (0..LC_MAX_PAYLOAD)
 *   4       N     payload
 *   4+N     2     CRC-16/CCITT-FALSE over bytes 2 .. 3+N (type, length, payload), low byte first
 *
 * CRC-16/CCITT-FALSE: polynomial 0x1021, init 0xFFFF, no reflection, no final xor;
 * check value crc("123456789") = 0x29B1.
 *
 * Sample payload (type LC_TYPE_SAMPLE, N = 10), firmware -> host, one per HX711 conversion:
 *   0  u16  sequence number (wraps at 65536; 0 at boot)
 *   2  u32  firmware time of the DOUT-ready edge [us] (wraps every 71.6 min)
 *   6  s24  raw HX711 counts (two's complement, 3 bytes)
 *   9  u8   flags (LC_FLAG_*)
 *
 * Commands, host -> firmware (N = 1):
 *   LC_TYPE_SET_RATE  payload: 0 = 10 SPS, 1 = 80 SPS (drives the HX711 RATE pin)
 *   LC_TYPE_SET_GAIN  payload: 128 or 64 (channel A gain of the next conversions)
 */
#ifndef QUADRUPED_LOADCELL_LC_FRAME_H
#define QUADRUPED_LOADCELL_LC_FRAME_H

#include <stdint.h>
#include <string.h>

#define LC_SYNC0 0xA5u
#define LC_SYNC1 0x5Au
#define LC_HEADER_SIZE 4u
#define LC_CRC_SIZE 2u
#define LC_MAX_PAYLOAD 16u
#define LC_MAX_FRAME (LC_HEADER_SIZE + LC_MAX_PAYLOAD + LC_CRC_SIZE)

#define LC_TYPE_SAMPLE 0x01u
#define LC_TYPE_SET_RATE 0x10u
#define LC_TYPE_SET_GAIN 0x11u

#define LC_SAMPLE_PAYLOAD 10u
#define LC_SAMPLE_FRAME (LC_HEADER_SIZE + LC_SAMPLE_PAYLOAD + LC_CRC_SIZE)

/* Sample flags. */
#define LC_FLAG_NOT_READY 0x01u /* DOUT stayed high past the timeout: raw is not a reading (0) */
#define LC_FLAG_SATURATED 0x02u /* raw at the HX711 output limit 0x7FFFFF or 0x800000 */
#define LC_FLAG_RESET 0x04u     /* one of the first LC_RESET_FRAMES frames after the Nano booted */
#define LC_FLAG_SETTLING 0x08u  /* conversion within the settling time after a rate or gain change */
#define LC_FLAG_BUTTON 0x10u    /* handle (dead-man) button held, debounced */
#define LC_FLAG_RATE_80 0x20u   /* RATE pin high: 80 SPS (else 10 SPS) */
#define LC_FLAG_GAIN_64 0x40u   /* this conversion used channel A gain 64 (else 128) */

#define LC_RESET_FRAMES 8u
#define LC_RAW_MAX 8388607L  /* 0x7FFFFF */
#define LC_RAW_MIN -8388608L /* 0x800000 */

#ifdef __cplusplus
extern "C"
{
#endif

  typedef struct
  {
    uint8_t type;
    uint8_t len;
    uint8_t payload[LC_MAX_PAYLOAD];
  } lc_frame_t;

  typedef struct
  {
    uint16_t seq;
    uint32_t time_us;
    int32_t raw; /* sign-extended 24-bit counts */
    uint8_t flags;
  } lc_sample_t;

  /* Streaming decoder: put one byte, then poll until LC_POLL_NEED_MORE. Bytes of a frame that fails
   * its CRC (or declares a length above LC_MAX_PAYLOAD) are rescanned from the byte after its first
   * sync byte, so a real frame hidden inside garbage is still found. */
  typedef struct
  {
    uint8_t buf[LC_MAX_FRAME];
    uint8_t n;
    uint32_t frames;        /* frames delivered */
    uint32_t crc_errors;    /* candidate frames with a wrong CRC */
    uint32_t len_errors;    /* candidate frames with a length above LC_MAX_PAYLOAD */
    uint32_t skipped_bytes; /* bytes dropped while hunting for a sync */
    uint32_t overruns;      /* bytes put while the buffer was full (put without poll) */
  } lc_decoder_t;

  enum
  {
    LC_POLL_NEED_MORE = 0,
    LC_POLL_FRAME = 1
  };

  static inline uint16_t lc_crc16_update(uint16_t crc, uint8_t byte)
  {
    uint8_t i;
    crc ^= (uint16_t)((uint16_t)byte << 8);
    for (i = 0; i < 8; ++i)
      crc = (crc & 0x8000u) ? (uint16_t)((crc << 1) ^ 0x1021u) : (uint16_t)(crc << 1);
    return crc;
  }

  static inline uint16_t lc_crc16(const uint8_t* data, uint16_t len)
  {
    uint16_t crc = 0xFFFFu;
    uint16_t i;
    for (i = 0; i < len; ++i)
      crc = lc_crc16_update(crc, data[i]);
    return crc;
  }

  /* Writes one frame into out (room for LC_HEADER_SIZE + len + LC_CRC_SIZE bytes).
   * Returns the frame size, or 0 if len > LC_MAX_PAYLOAD. */
  static inline uint8_t lc_encode(uint8_t type, const uint8_t* payload, uint8_t len, uint8_t* out)
  {
    uint16_t crc;
    if (len > LC_MAX_PAYLOAD)
      return 0;
    out[0] = LC_SYNC0;
    out[1] = LC_SYNC1;
    out[2] = type;
    out[3] = len;
    if (len > 0)
      memcpy(out + LC_HEADER_SIZE, payload, len);
    crc = lc_crc16(out + 2, (uint16_t)(2u + len));
    out[LC_HEADER_SIZE + len] = (uint8_t)(crc & 0xFFu);
    out[LC_HEADER_SIZE + len + 1] = (uint8_t)(crc >> 8);
    return (uint8_t)(LC_HEADER_SIZE + len + LC_CRC_SIZE);
  }

  static inline void lc_sample_pack(const lc_sample_t* s, uint8_t* p)
  {
    const uint32_t raw = (uint32_t)s->raw;
    p[0] = (uint8_t)(s->seq & 0xFFu);
    p[1] = (uint8_t)(s->seq >> 8);
    p[2] = (uint8_t)(s->time_us & 0xFFu);
    p[3] = (uint8_t)((s->time_us >> 8) & 0xFFu);
    p[4] = (uint8_t)((s->time_us >> 16) & 0xFFu);
    p[5] = (uint8_t)((s->time_us >> 24) & 0xFFu);
    p[6] = (uint8_t)(raw & 0xFFu);
    p[7] = (uint8_t)((raw >> 8) & 0xFFu);
    p[8] = (uint8_t)((raw >> 16) & 0xFFu);
    p[9] = s->flags;
  }

  /* Encodes a sample frame (LC_SAMPLE_FRAME bytes) into out; returns its size. */
  static inline uint8_t lc_encode_sample(const lc_sample_t* s, uint8_t* out)
  {
    uint8_t p[LC_SAMPLE_PAYLOAD];
    lc_sample_pack(s, p);
    return lc_encode(LC_TYPE_SAMPLE, p, LC_SAMPLE_PAYLOAD, out);
  }

  /* Returns 1 and fills s if f is a well-formed sample frame, else 0. */
  static inline int lc_sample_unpack(const lc_frame_t* f, lc_sample_t* s)
  {
    const uint8_t* p = f->payload;
    uint32_t raw;
    if (f->type != LC_TYPE_SAMPLE || f->len != LC_SAMPLE_PAYLOAD)
      return 0;
    s->seq = (uint16_t)(p[0] | ((uint16_t)p[1] << 8));
    s->time_us = (uint32_t)p[2] | ((uint32_t)p[3] << 8) | ((uint32_t)p[4] << 16) | ((uint32_t)p[5] << 24);
    raw = (uint32_t)p[6] | ((uint32_t)p[7] << 8) | ((uint32_t)p[8] << 16);
    if (raw & 0x800000ul)
      raw |= 0xFF000000ul; /* sign-extend the 24-bit two's complement value */
    s->raw = (int32_t)raw;
    s->flags = p[9];
    return 1;
  }

  static inline void lc_decoder_init(lc_decoder_t* d)
  {
    memset(d, 0, sizeof(*d));
  }

  /* Appends one received byte. Returns 0, or -1 (byte dropped, counted) if the previous poll did not
   * run to LC_POLL_NEED_MORE. */
  static inline int lc_decoder_put(lc_decoder_t* d, uint8_t byte)
  {
    if (d->n >= LC_MAX_FRAME)
    {
      ++d->overruns;
      return -1;
    }
    d->buf[d->n++] = byte;
    return 0;
  }

  static inline void lc_decoder_drop_(lc_decoder_t* d, uint8_t count)
  {
    if (count >= d->n)
    {
      d->n = 0;
      return;
    }
    memmove(d->buf, d->buf + count, (size_t)(d->n - count));
    d->n = (uint8_t)(d->n - count);
  }

  /* Returns LC_POLL_FRAME with *out filled when a valid frame is complete, else LC_POLL_NEED_MORE.
   * Call again after LC_POLL_FRAME: the buffer may hold the start of the next frame. */
  static inline int lc_decoder_poll(lc_decoder_t* d, lc_frame_t* out)
  {
    for (;;)
    {
      uint8_t len, total;
      uint16_t crc;
      if (d->n == 0)
        return LC_POLL_NEED_MORE;
      if (d->buf[0] != LC_SYNC0 || (d->n >= 2 && d->buf[1] != LC_SYNC1))
      {
        ++d->skipped_bytes;
        lc_decoder_drop_(d, 1);
        continue;
      }
      if (d->n < LC_HEADER_SIZE)
        return LC_POLL_NEED_MORE;
      len = d->buf[3];
      if (len > LC_MAX_PAYLOAD)
      {
        ++d->len_errors;
        lc_decoder_drop_(d, 1);
        continue;
      }
      total = (uint8_t)(LC_HEADER_SIZE + len + LC_CRC_SIZE);
      if (d->n < total)
        return LC_POLL_NEED_MORE;
      crc = lc_crc16(d->buf + 2, (uint16_t)(2u + len));
      if ((uint8_t)(crc & 0xFFu) != d->buf[LC_HEADER_SIZE + len] ||
          (uint8_t)(crc >> 8) != d->buf[LC_HEADER_SIZE + len + 1])
      {
        ++d->crc_errors;
        lc_decoder_drop_(d, 1);
        continue;
      }
      out->type = d->buf[2];
      out->len = len;
      if (len > 0)
        memcpy(out->payload, d->buf + LC_HEADER_SIZE, len);
      ++d->frames;
      lc_decoder_drop_(d, total);
      return LC_POLL_FRAME;
    }
  }

#ifdef __cplusplus
}
#endif

#endif /* QUADRUPED_LOADCELL_LC_FRAME_H */
