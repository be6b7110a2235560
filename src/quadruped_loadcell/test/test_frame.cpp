// lc_frame.h against fixed vectors computed independently (a bitwise CRC-16/CCITT-FALSE in Python,
// see README "Frame"), plus resync over garbage and truncated frames.
#include "quadruped_loadcell/lc_frame.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace
{
struct Vector
{
  lc_sample_t sample;
  std::vector<std::uint8_t> bytes;
};

const std::vector<Vector>& vectors()
{
  static const std::vector<Vector> v = {
      {{0, 0, 0, 0}, {0xA5, 0x5A, 0x01, 0x0A, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xB1, 0x85}},
      {{0x1234, 0x89ABCDEFu, -1, 0x14},
       {0xA5, 0x5A, 0x01, 0x0A, 0x34, 0x12, 0xEF, 0xCD, 0xAB, 0x89, 0xFF, 0xFF, 0xFF, 0x14, 0xCE, 0x58}},
      {{65535, 4294967295u, -8388608, 0x02},
       {0xA5, 0x5A, 0x01, 0x0A, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x00, 0x00, 0x80, 0x02, 0x7C, 0x60}},
      {{7, 1000000, 8388607, 0x22},
       {0xA5, 0x5A, 0x01, 0x0A, 0x07, 0x00, 0x40, 0x42, 0x0F, 0x00, 0xFF, 0xFF, 0x7F, 0x22, 0x10, 0x8F}},
  };
  return v;
}

std::vector<lc_sample_t> decodeAll(lc_decoder_t* d, const std::vector<std::uint8_t>& bytes)
{
  std::vector<lc_sample_t> out;
  lc_frame_t f;
  for (std::uint8_t b : bytes)
  {
    EXPECT_EQ(0, lc_decoder_put(d, b));
    while (lc_decoder_poll(d, &f) == LC_POLL_FRAME)
    {
      lc_sample_t s;
      if (lc_sample_unpack(&f, &s))
        out.push_back(s);
    }
  }
  return out;
}

std::vector<std::uint8_t> encode(const lc_sample_t& s)
{
  std::vector<std::uint8_t> b(LC_SAMPLE_FRAME);
  EXPECT_EQ(LC_SAMPLE_FRAME, lc_encode_sample(&s, b.data()));
  return b;
}

TEST(Crc16, CheckValueAndEdgeCases)
{
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(0x29B1, lc_crc16(check, sizeof(check)));  // the catalogue check value of CCITT-FALSE
  EXPECT_EQ(0xFFFF, lc_crc16(nullptr, 0));
  const std::uint8_t zero = 0;
  EXPECT_EQ(0xE1F0, lc_crc16(&zero, 1));
}

TEST(Frame, EncodesFixedVectors)
{
  for (const Vector& v : vectors())
    EXPECT_EQ(v.bytes, encode(v.sample));
}

TEST(Frame, EncodesCommands)
{
  std::uint8_t out[LC_MAX_FRAME];
  const std::uint8_t rate = 1, gain = 64;
  ASSERT_EQ(7, lc_encode(LC_TYPE_SET_RATE, &rate, 1, out));
  EXPECT_EQ((std::vector<std::uint8_t>{0xA5, 0x5A, 0x10, 0x01, 0x01, 0xEF, 0xAC}),
            std::vector<std::uint8_t>(out, out + 7));
  ASSERT_EQ(7, lc_encode(LC_TYPE_SET_GAIN, &gain, 1, out));
  EXPECT_EQ((std::vector<std::uint8_t>{0xA5, 0x5A, 0x11, 0x01, 0x40, 0x3A, 0xC3}),
            std::vector<std::uint8_t>(out, out + 7));
  std::uint8_t big[LC_MAX_PAYLOAD + 1] = {};
  EXPECT_EQ(0, lc_encode(LC_TYPE_SAMPLE, big, LC_MAX_PAYLOAD + 1, out));
}

TEST(Frame, DecodesFixedVectorsWithSignExtension)
{
  lc_decoder_t d;
  lc_decoder_init(&d);
  std::vector<std::uint8_t> all;
  for (const Vector& v : vectors())
    all.insert(all.end(), v.bytes.begin(), v.bytes.end());
  const auto got = decodeAll(&d, all);
  ASSERT_EQ(vectors().size(), got.size());
  for (std::size_t i = 0; i < got.size(); ++i)
  {
    EXPECT_EQ(vectors()[i].sample.seq, got[i].seq);
    EXPECT_EQ(vectors()[i].sample.time_us, got[i].time_us);
    EXPECT_EQ(vectors()[i].sample.raw, got[i].raw);
    EXPECT_EQ(vectors()[i].sample.flags, got[i].flags);
  }
  EXPECT_EQ(0u, d.crc_errors + d.len_errors + d.skipped_bytes);
}

TEST(Frame, EveryBitFlipIsRejected)
{
  // CRC-16 detects every single-bit error; a flipped sync or length byte must not yield a frame either.
  const std::vector<std::uint8_t> good = vectors()[1].bytes;
  for (std::size_t bit = 0; bit < good.size() * 8; ++bit)
  {
    std::vector<std::uint8_t> bad = good;
    bad[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    lc_decoder_t d;
    lc_decoder_init(&d);
    EXPECT_TRUE(decodeAll(&d, bad).empty()) << "bit " << bit;
  }
}

TEST(Frame, ResyncsOverRandomGarbageAndTruncatedFrames)
{
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 40), kind(0, 3);
  std::vector<std::uint8_t> stream;
  std::vector<lc_sample_t> sent;
  for (int i = 0; i < 2000; ++i)
  {
    const int k = kind(rng);
    if (k == 0)  // garbage, sometimes with fake sync bytes and headers
    {
      for (int j = len(rng); j > 0; --j)
        stream.push_back(j % 7 == 0 ? LC_SYNC0 : (j % 11 == 0 ? LC_SYNC1 : static_cast<std::uint8_t>(byte(rng))));
    }
    else if (k == 1)  // a truncated frame
    {
      const lc_sample_t s{static_cast<std::uint16_t>(i), 1u, 77, 0};
      const auto b = encode(s);
      const int cut = 1 + (byte(rng) % (LC_SAMPLE_FRAME - 1));
      stream.insert(stream.end(), b.begin(), b.begin() + cut);
    }
    else
    {
      const lc_sample_t s{static_cast<std::uint16_t>(i), static_cast<std::uint32_t>(i) * 12500u,
                          byte(rng) * 30000 - 3840000, static_cast<std::uint8_t>(byte(rng) & 0x7F)};
      const auto b = encode(s);
      stream.insert(stream.end(), b.begin(), b.end());
      sent.push_back(s);
    }
  }
  lc_decoder_t d;
  lc_decoder_init(&d);
  const auto got = decodeAll(&d, stream);
  // Every whole frame is found; nothing that was not sent appears (a forged frame in random garbage
  // would need a valid CRC: the seeded stream has none, and the test would show it).
  ASSERT_EQ(sent.size(), got.size());
  for (std::size_t i = 0; i < got.size(); ++i)
  {
    EXPECT_EQ(sent[i].seq, got[i].seq);
    EXPECT_EQ(sent[i].raw, got[i].raw);
    EXPECT_EQ(sent[i].time_us, got[i].time_us);
    EXPECT_EQ(sent[i].flags, got[i].flags);
  }
  EXPECT_GT(d.skipped_bytes, 0u);
  EXPECT_GT(d.crc_errors + d.len_errors, 0u);
}

TEST(Frame, FindsAFrameInsideAFalseHeader)
{
  // A garbage header announcing 16 bytes swallows a real frame and the start of the next; once the
  // 22 bytes are in, its CRC fails and the rescan finds both frames.
  std::vector<std::uint8_t> stream = {LC_SYNC0, LC_SYNC1, 0x01, 16};
  const auto b = encode({9, 99, -5, 0});
  const auto c = encode({10, 199, 6, 0});
  stream.insert(stream.end(), b.begin(), b.end());
  stream.insert(stream.end(), c.begin(), c.end());
  lc_decoder_t d;
  lc_decoder_init(&d);
  const auto got = decodeAll(&d, stream);
  ASSERT_EQ(2u, got.size());
  EXPECT_EQ(-5, got[0].raw);
  EXPECT_EQ(6, got[1].raw);
  EXPECT_EQ(1u, d.crc_errors);
}

TEST(Frame, OverlongLengthIsALengthError)
{
  const std::vector<std::uint8_t> stream = {LC_SYNC0, LC_SYNC1, 0x01, LC_MAX_PAYLOAD + 1, 0, 0};
  lc_decoder_t d;
  lc_decoder_init(&d);
  EXPECT_TRUE(decodeAll(&d, stream).empty());
  EXPECT_EQ(1u, d.len_errors);
}

TEST(Frame, PutWithoutPollIsCountedNotOverflowing)
{
  lc_decoder_t d;
  lc_decoder_init(&d);
  for (unsigned i = 0; i < LC_MAX_FRAME; ++i)
    EXPECT_EQ(0, lc_decoder_put(&d, i == 0 ? LC_SYNC0 : 0));
  EXPECT_EQ(-1, lc_decoder_put(&d, 0));
  EXPECT_EQ(1u, d.overruns);
}

TEST(Frame, UnpackRejectsOtherTypesAndLengths)
{
  lc_frame_t f{};
  lc_sample_t s;
  f.type = LC_TYPE_SET_RATE;
  f.len = LC_SAMPLE_PAYLOAD;
  EXPECT_EQ(0, lc_sample_unpack(&f, &s));
  f.type = LC_TYPE_SAMPLE;
  f.len = LC_SAMPLE_PAYLOAD - 1;
  EXPECT_EQ(0, lc_sample_unpack(&f, &s));
}
}  // namespace
