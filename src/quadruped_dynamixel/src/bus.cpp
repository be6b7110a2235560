#include "quadruped_dynamixel/bus.h"

#include <algorithm>
#include <chrono>

namespace quadruped_dynamixel
{
using Clock = std::chrono::steady_clock;
using namespace protocol;

const char* resultName(Result r)
{
  switch (r)
  {
    case Result::kOk:
      return "ok";
    case Result::kTimeout:
      return "timeout";
    case Result::kCorrupt:
      return "corrupted reply";
    case Result::kStatusError:
      return "status error";
  }
  return "?";
}

Bus::Bus(Port& port, const BusOptions& options) : port_(port), options_(options)
{
  rx_.resize(4096);
}

double Bus::wireTime(std::size_t bytes) const
{
  return 10.0 * static_cast<double>(bytes) / port_.baud();
}

double Bus::cycleTime(std::size_t n, std::size_t length, std::size_t write_length, bool fast) const
{
  const std::size_t read_tx = 14 + n;
  const std::size_t read_rx = fast ? fastSyncReplySize(n, length) : n * statusSize(length);
  const std::size_t write_tx = 14 + n * (1 + write_length);
  return wireTime(read_tx + read_rx + write_tx) + n * options_.return_delay + options_.latency;
}

double Bus::replyTimeout(std::size_t tx_bytes, std::size_t rx_bytes, std::size_t servos) const
{
  return wireTime(tx_bytes + rx_bytes) + servos * options_.return_delay + options_.latency + options_.timeout_margin;
}

void Bus::send(const std::vector<std::uint8_t>& packet)
{
  // Anything still unread is late and belongs to an earlier request.
  port_.discardInput();
  parser_.clear();
  ++counters_.transactions;
  port_.write(packet.data(), packet.size());
}

void Bus::collect(const std::vector<std::uint8_t>& ids, std::vector<ServoReply>& replies, std::vector<bool>& pending,
                  double timeout, bool fast, std::uint16_t length)
{
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout));
  std::size_t left = static_cast<std::size_t>(std::count(pending.begin(), pending.end(), true));
  const std::uint64_t corrupt_before = parser_.counters().crc_errors + parser_.counters().bad_length;
  while (left > 0)
  {
    while (left > 0 && parser_.next(packet_))
    {
      if (packet_.instruction != kStatus)
      {
        ++counters_.stray;  // e.g. our own request echoed by a half-duplex adapter
        continue;
      }
      if (fast && packet_.id == kBroadcastId)
      {
        if (!splitFastSync(packet_, length, slots_))
        {
          ++counters_.corrupt;
          continue;
        }
        for (const auto& s : slots_)
        {
          const auto it = std::find(ids.begin(), ids.end(), s.id);
          const std::size_t k = static_cast<std::size_t>(it - ids.begin());
          if (it == ids.end() || !pending[k])
            continue;
          replies[k].ok = true;
          replies[k].error = s.error;
          replies[k].data.assign(s.data, s.data + length);
          pending[k] = false;
          --left;
        }
        continue;
      }
      const auto it = std::find(ids.begin(), ids.end(), packet_.id);
      const std::size_t k = static_cast<std::size_t>(it - ids.begin());
      if (it == ids.end() || !pending[k] || packet_.payload.empty())
      {
        ++counters_.stray;
        continue;
      }
      const std::size_t nparams = packet_.payload.size() - 1;
      if (length != 0xFFFF && nparams != length)
      {
        ++counters_.corrupt;
        continue;
      }
      replies[k].ok = true;
      replies[k].error = packet_.payload[0];
      replies[k].data.assign(packet_.payload.begin() + 1, packet_.payload.end());
      pending[k] = false;
      --left;
    }
    if (left == 0)
      break;
    const auto now = Clock::now();
    if (now >= deadline)
      break;
    const auto wait = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
    const std::size_t got = port_.read(rx_.data(), rx_.size(), std::max(wait, std::chrono::microseconds(1)));
    if (got > 0)
      parser_.feed(rx_.data(), got);
  }
  counters_.corrupt += parser_.counters().crc_errors + parser_.counters().bad_length - corrupt_before;
}

Result Bus::single(const std::vector<std::uint8_t>& packet, std::uint8_t id, std::size_t reply_params,
                   std::vector<std::uint8_t>* data, std::uint8_t* error)
{
  thread_local std::vector<std::uint8_t> ids(1);
  thread_local std::vector<ServoReply> replies(1);
  thread_local std::vector<bool> pending(1);
  ids[0] = id;
  Result result = Result::kTimeout;
  for (int attempt = 0; attempt <= options_.retries; ++attempt)
  {
    if (attempt > 0)
      ++counters_.retries;
    const std::uint64_t corrupt_before = counters_.corrupt;
    replies[0].ok = false;
    pending[0] = true;
    send(packet);
    collect(ids, replies, pending, replyTimeout(packet.size(), statusSize(reply_params), 1), false,
            static_cast<std::uint16_t>(reply_params));
    if (replies[0].ok)
    {
      if (error)
        *error = replies[0].error;
      if (data)
        *data = replies[0].data;
      if (replies[0].error & 0x7F)
      {
        ++counters_.status_errors;
        return Result::kStatusError;
      }
      return Result::kOk;
    }
    ++counters_.timeouts;
    result = counters_.corrupt > corrupt_before ? Result::kCorrupt : Result::kTimeout;
  }
  return result;
}

Result Bus::ping(std::uint8_t id, std::uint16_t* model, std::uint8_t* firmware, std::uint8_t* error)
{
  buildPing(id, tx_);
  std::vector<std::uint8_t> data;
  const Result r = single(tx_, id, 3, &data, error);
  if (r == Result::kOk && data.size() == 3)
  {
    if (model)
      *model = getU16(data.data());
    if (firmware)
      *firmware = data[2];
  }
  return r;
}

Result Bus::read(std::uint8_t id, std::uint16_t address, std::uint16_t length, std::vector<std::uint8_t>& data,
                 std::uint8_t* error)
{
  buildRead(id, address, length, tx_);
  return single(tx_, id, length, &data, error);
}

Result Bus::write(std::uint8_t id, std::uint16_t address, const std::uint8_t* data, std::size_t n, std::uint8_t* error)
{
  buildWrite(id, address, data, n, tx_);
  return single(tx_, id, 0, nullptr, error);
}

Result Bus::write1(std::uint8_t id, std::uint16_t address, std::uint8_t v, std::uint8_t* error)
{
  return write(id, address, &v, 1, error);
}

Result Bus::write2(std::uint8_t id, std::uint16_t address, std::uint16_t v, std::uint8_t* error)
{
  const std::uint8_t b[2] = {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8)};
  return write(id, address, b, 2, error);
}

Result Bus::write4(std::uint8_t id, std::uint16_t address, std::uint32_t v, std::uint8_t* error)
{
  std::uint8_t b[4];
  putU32(b, v);
  return write(id, address, b, 4, error);
}

Result Bus::reboot(std::uint8_t id, std::uint8_t* error)
{
  buildReboot(id, tx_);
  return single(tx_, id, 0, nullptr, error);
}

void Bus::syncWrite(std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids,
                    const std::uint8_t* data)
{
  buildSyncWrite(address, length, ids, data, tx_);
  send(tx_);
}

std::size_t Bus::syncRead(bool fast, std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids,
                          std::vector<ServoReply>& replies)
{
  replies.resize(ids.size());
  for (auto& r : replies)
    r.ok = false;
  std::vector<bool> pending(ids.size(), true);
  buildSyncRead(fast, address, length, ids, tx_);
  send(tx_);
  const std::size_t rx = fast ? fastSyncReplySize(ids.size(), length) : ids.size() * statusSize(length);
  collect(ids, replies, pending, replyTimeout(tx_.size(), rx, ids.size()), fast, length);
  for (int attempt = 0; attempt < options_.retries; ++attempt)
  {
    missing_.clear();
    for (std::size_t k = 0; k < ids.size(); ++k)
      if (pending[k])
        missing_.push_back(ids[k]);
    if (missing_.empty())
      break;
    ++counters_.retries;
    // Plain Sync Read for the retry: one silent servo then does not cost the others their reply.
    std::vector<bool> mpending(missing_.size(), true);
    retry_replies_.resize(missing_.size());
    for (auto& r : retry_replies_)
      r.ok = false;
    buildSyncRead(false, address, length, missing_, tx_);
    send(tx_);
    collect(missing_, retry_replies_, mpending,
            replyTimeout(tx_.size(), missing_.size() * statusSize(length), missing_.size()), false, length);
    for (std::size_t m = 0; m < missing_.size(); ++m)
    {
      if (!retry_replies_[m].ok)
        continue;
      const std::size_t k = static_cast<std::size_t>(std::find(ids.begin(), ids.end(), missing_[m]) - ids.begin());
      std::swap(replies[k], retry_replies_[m]);
      pending[k] = false;
    }
  }
  std::size_t ok = 0;
  for (std::size_t k = 0; k < ids.size(); ++k)
  {
    if (pending[k])
      ++counters_.timeouts;
    else
      ++ok;
  }
  return ok;
}

std::size_t Bus::bulkRead(const std::vector<BulkReadItem>& items, std::vector<ServoReply>& replies)
{
  std::vector<std::uint8_t> ids;
  std::size_t rx = 0;
  for (const auto& it : items)
  {
    ids.push_back(it.id);
    rx += statusSize(it.length);
  }
  replies.resize(items.size());
  for (auto& r : replies)
    r.ok = false;
  std::vector<bool> pending(items.size(), true);
  buildBulkRead(items, tx_);
  send(tx_);
  // Lengths differ per servo: checked below instead of in collect().
  collect(ids, replies, pending, replyTimeout(tx_.size(), rx, items.size()), false, 0xFFFF);
  std::size_t ok = 0;
  for (std::size_t k = 0; k < items.size(); ++k)
  {
    if (replies[k].ok && replies[k].data.size() != items[k].length)
    {
      replies[k].ok = false;
      ++counters_.corrupt;
    }
    if (replies[k].ok)
      ++ok;
    else
      ++counters_.timeouts;
  }
  return ok;
}
}  // namespace quadruped_dynamixel
