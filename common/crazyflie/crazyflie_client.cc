#include "crazyflie/crazyflie_client.h"

#include <algorithm>
#include <cmath>

#include "crtp/commander_packets.h"
#include "crtp/crtp_packet.h"
#include "crtp/link_packets.h"
#include "crtp/localization_packets.h"
#include "crtp/log_value_decoder.h"

namespace skyshield::crazyflie {

namespace {

constexpr size_t kMaxQueuedReplies = 64;

bool IsPort(const radio::Packet& packet, crtp::Port port, uint8_t channel) {
  const auto frame = crtp::DecodeFrame(crtp::AsSpan(packet));
  return frame.ok() && frame.value().port == static_cast<uint8_t>(port) && frame.value().channel == channel;
}

/// A reply on `port`/`channel` whose payload starts with `prefix`.
std::function<bool(const radio::Packet&)> ReplyStartingWith(crtp::Port port, uint8_t channel, std::vector<uint8_t> prefix) {
  return [port, channel, prefix = std::move(prefix)](const radio::Packet& p) {
    if (!IsPort(p, port, channel) || p.size() < 1 + prefix.size()) return false;
    return std::equal(prefix.begin(), prefix.end(), p.begin() + 1);
  };
}

std::vector<uint8_t> U16(uint8_t command, uint16_t id) {
  return {command, static_cast<uint8_t>(id & 0xFF), static_cast<uint8_t>(id >> 8)};
}

}  // namespace

CrazyflieClient::CrazyflieClient(radio::CrtpLink& link, ClientOptions options) : link_(link), options_(std::move(options)) {
  if (options_.log_period_ms < 10 || options_.log_period_ms > 2550 || options_.log_period_ms % 10 != 0) {
    throw std::invalid_argument("log period must be a multiple of 10 ms in 10..2550, got " + std::to_string(options_.log_period_ms));
  }
  if (options_.attempts < 1) throw std::invalid_argument("attempts must be >= 1, got " + std::to_string(options_.attempts));
  if (options_.request_timeout.count() <= 0) throw std::invalid_argument("request timeout must be positive");
  receiver_ = std::thread([this] { ReceiveLoop(); });
}

CrazyflieClient::~CrazyflieClient() {
  stop_ = true;
  if (receiver_.joinable()) receiver_.join();
}

void CrazyflieClient::ReceiveLoop() {
  while (!stop_) {
    std::optional<radio::Packet> packet = link_.Receive(std::chrono::milliseconds(20));
    if (!packet) continue;
    if (IsPort(*packet, crtp::Port::kLog, crtp::kLogDataChannel)) {
      OnLogData(*packet);
      continue;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (!crtp::DecodeFrame(crtp::AsSpan(*packet)).ok()) {
      ++counters_.bad_packets;
      continue;
    }
    if (replies_.size() >= kMaxQueuedReplies) {
      replies_.pop_front();
      ++counters_.other_packets;
    }
    replies_.push_back(std::move(*packet));
    changed_.notify_all();
  }
}

void CrazyflieClient::OnLogData(const radio::Packet& packet) {
  const auto data = crtp::DecodeLogData(crtp::AsSpan(packet));
  std::lock_guard<std::mutex> lock(mutex_);
  if (!data.ok()) {
    ++counters_.bad_packets;
    return;
  }
  const auto block = std::find_if(blocks_.begin(), blocks_.end(), [&](const Block& b) { return b.id == data.value().block_id; });
  if (block == blocks_.end()) {
    ++counters_.bad_packets;
    return;
  }
  const auto values = crtp::DecodeLogValues(crtp::LogBlockLayout(block->types), crtp::AsSpan(data.value().values));
  if (!values.ok()) {
    ++counters_.bad_packets;
    return;
  }
  ++counters_.log_packets;
  const uint32_t t = data.value().timestamp_ms;
  // A round: every started block has sent fresh values since the last sample. Each block runs on its own timer
  // in the firmware (log.c: one timer per block), so their timestamps differ by the blocks' phases; a block
  // heard twice within one round means another block's packet of that round was lost (counted).
  if (!fresh_.insert(block->id).second && !round_damaged_) {
    ++counters_.incomplete_samples;
    round_damaged_ = true;
  }
  latest_values_[block->id] = values.value();
  if (block->id == 1) state_timestamp_ms_ = t;
  if (fresh_.size() < blocks_.size()) return;
  fresh_.clear();
  round_damaged_ = false;
  auto& parts = latest_values_;
  // Every block of this round is in: one sample.
  CopterSample sample;
  sample.index = latest_ ? latest_->index + 1 : 1;
  sample.timestamp_ms = state_timestamp_ms_;
  sample.received_at = std::chrono::steady_clock::now();
  const std::vector<double>& state = parts[1];
  sample.position_m = Eigen::Vector3d(state[0], state[1], state[2]);
  sample.velocity_mps = Eigen::Vector3d(state[3], state[4], state[5]);
  const std::vector<double>& attitude = parts[2];
  sample.roll_deg = attitude[0];
  sample.pitch_deg = attitude[1];
  sample.yaw_deg = attitude[2];
  sample.vbat_v = attitude[3];
  if (parts.count(3) != 0 && parts.count(4) != 0) {
    const std::vector<double>& truth = parts[3];
    const std::vector<double>& contact = parts[4];
    sample.has_truth = true;
    SimTruth& s = sample.truth;
    s.position_m = Eigen::Vector3d(truth[0], truth[1], truth[2]);
    s.velocity_mps = Eigen::Vector3d(truth[3], truth[4], truth[5]);
    s.roll_deg = contact[0];
    s.pitch_deg = contact[1];
    s.wall_clearance_m = contact[2];
    s.collided = contact[3] != 0.0;
  }
  if (parts.count(5) != 0) {
    const std::vector<double>& variance = parts[5];
    sample.has_position_variance = true;
    sample.position_variance_m2 = Eigen::Vector3d(variance[0], variance[1], variance[2]);
  }
  latest_ = sample;
  ++counters_.samples;
  changed_.notify_all();
}

bool CrazyflieClient::SendPacket(const radio::Packet& packet) {
  const bool sent = link_.Send(packet);
  if (!sent) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.send_failures;
  }
  return sent;
}

radio::Packet CrazyflieClient::Request(const std::string& step, const radio::Packet& request,
                                       const std::function<bool(const radio::Packet&)>& match) {
  for (int attempt = 0; attempt < options_.attempts; ++attempt) {
    if (!link_.connected()) throw ConnectError(step + ": the link " + link_.uri() + " is down");
    SendPacket(request);
    std::unique_lock<std::mutex> lock(mutex_);
    const auto deadline = std::chrono::steady_clock::now() + options_.request_timeout;
    while (true) {
      for (auto it = replies_.begin(); it != replies_.end(); ++it) {
        if (match(*it)) {
          radio::Packet reply = std::move(*it);
          replies_.erase(it);
          return reply;
        }
      }
      if (changed_.wait_until(lock, deadline) == std::cv_status::timeout) break;
    }
  }
  throw ConnectError(step + ": no answer after " + std::to_string(options_.attempts) + " attempts of " +
                     std::to_string(options_.request_timeout.count()) + " ms on " + link_.uri());
}

LogToc CrazyflieClient::DownloadLogToc(ConnectReport& report) {
  const radio::Packet info_reply =
      Request("log TOC info", crtp::EncodeLogTocInfoRequest(), ReplyStartingWith(crtp::Port::kLog, crtp::kLogTocChannel, {crtp::kLogTocGetInfoV2}));
  const auto info = crtp::DecodeLogTocInfoReply(crtp::AsSpan(info_reply));
  if (!info.ok()) throw ConnectError("log TOC info: " + info.error().message);
  report.log_toc_crc = info.value().crc;
  std::string why;
  if (!options_.toc_cache_dir.empty()) {
    if (auto cached = LogToc::Load(options_.toc_cache_dir, info.value().crc, info.value().variable_count, &why)) {
      report.log_toc_from_cache = true;
      report.log_variables = cached->size();
      return *cached;
    }
  }
  std::vector<crtp::LogTocItem> items;
  for (uint16_t id = 0; id < info.value().variable_count; ++id) {
    const radio::Packet reply = Request("log TOC item " + std::to_string(id), crtp::EncodeLogTocItemRequest(id),
                                        ReplyStartingWith(crtp::Port::kLog, crtp::kLogTocChannel, U16(crtp::kLogTocGetItemV2, id)));
    const auto item = crtp::DecodeLogTocItemReply(crtp::AsSpan(reply));
    if (!item.ok()) throw ConnectError("log TOC item " + std::to_string(id) + ": " + item.error().message);
    items.push_back(item.value());
  }
  LogToc toc(info.value().crc, std::move(items));
  if (!options_.toc_cache_dir.empty()) toc.Save(options_.toc_cache_dir, &why);  // a failed cache only costs time
  report.log_variables = toc.size();
  return toc;
}

void CrazyflieClient::StartBlocks(const LogToc& toc, ConnectReport& report) {
  std::vector<Block> blocks = {
      {1, {"stateEstimate.x", "stateEstimate.y", "stateEstimate.z", "stateEstimate.vx", "stateEstimate.vy", "stateEstimate.vz"}, {}},
      {2, {"stabilizer.roll", "stabilizer.pitch", "stabilizer.yaw", "pm.vbat"}, {}},
  };
  report.sim_truth = toc.Find("sim.x").has_value() && toc.Find("sim.collided").has_value();
  if (report.sim_truth) {
    blocks.push_back({3, {"sim.x", "sim.y", "sim.z", "sim.vx", "sim.vy", "sim.vz"}, {}});
    blocks.push_back({4, {"sim.roll", "sim.pitch", "sim.wall_clearance", "sim.collided"}, {}});
  }
  report.position_variance = toc.Find("kalman.varX") && toc.Find("kalman.varY") && toc.Find("kalman.varZ");
  if (report.position_variance) blocks.push_back({5, {"kalman.varX", "kalman.varY", "kalman.varZ"}, {}});
  Request("log reset", crtp::EncodeLogReset(),
          ReplyStartingWith(crtp::Port::kLog, crtp::kLogControlChannel, {static_cast<uint8_t>(crtp::LogControlCommand::kReset)}));
  for (Block& block : blocks) {
    crtp::LogCreateBlock create;
    create.block_id = block.id;
    for (const std::string& name : block.names) {
      const auto item = toc.Find(name);
      if (!item) throw ConnectError("log block " + std::to_string(block.id) + ": the copter has no log variable '" + name + "'");
      // Floats as floats; the collision flag as the byte it is.
      block.types.push_back(item->type == crtp::LogVariableType::kFp16 ? crtp::LogVariableType::kFloat : item->type);
      create.variables.push_back({block.types.back(), item->id});
    }
    const std::string step = "log block " + std::to_string(block.id);
    const radio::Packet created = Request(step + " create", crtp::EncodeLogCreateBlock(create),
                                          ReplyStartingWith(crtp::Port::kLog, crtp::kLogControlChannel,
                                                            {static_cast<uint8_t>(crtp::LogControlCommand::kCreateBlockV2), block.id}));
    const auto reply = crtp::DecodeLogControlReply(crtp::AsSpan(created));
    // A create whose reply was lost is sent again and refused EEXIST: the block is the one the first attempt
    // made (the log reset above deleted every other), so it stands, as in cflib (log.py _new_packet_cb).
    if (!reply.ok() || (reply.value().status != crtp::kLogStatusOk && reply.value().status != crtp::kLogStatusExists)) {
      throw ConnectError(step + " create: refused (status " + (reply.ok() ? std::to_string(reply.value().status) : reply.error().message) + ")");
    }
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    blocks_ = blocks;  // before the start: the first data packet may come at once
    latest_values_.clear();
    fresh_.clear();
  }
  for (const Block& block : blocks) {
    const std::string step = "log block " + std::to_string(block.id) + " start";
    const radio::Packet started = Request(step, crtp::EncodeLogStartBlock({block.id, options_.log_period_ms}),
                                          ReplyStartingWith(crtp::Port::kLog, crtp::kLogControlChannel,
                                                            {static_cast<uint8_t>(crtp::LogControlCommand::kStartBlock), block.id}));
    const auto reply = crtp::DecodeLogControlReply(crtp::AsSpan(started));
    if (!reply.ok() || reply.value().status != crtp::kLogStatusOk) {
      throw ConnectError(step + ": refused (status " + (reply.ok() ? std::to_string(reply.value().status) : reply.error().message) + ")");
    }
  }
}

std::map<std::string, CrazyflieClient::ParamInfo> CrazyflieClient::DownloadParamToc(ConnectReport& report) {
  const radio::Packet info_reply = Request("param TOC info", crtp::EncodeParamTocInfoRequest(),
                                           ReplyStartingWith(crtp::Port::kParam, crtp::kParamTocChannel, {crtp::kParamTocGetInfoV2}));
  const auto info = crtp::DecodeParamTocInfoReply(crtp::AsSpan(info_reply));
  if (!info.ok()) throw ConnectError("param TOC info: " + info.error().message);
  std::map<std::string, ParamInfo> params;
  for (uint16_t id = 0; id < info.value().parameter_count; ++id) {
    const radio::Packet reply = Request("param TOC item " + std::to_string(id), crtp::EncodeParamTocItemRequest(id),
                                        ReplyStartingWith(crtp::Port::kParam, crtp::kParamTocChannel, U16(crtp::kParamTocGetItemV2, id)));
    const auto item = crtp::DecodeParamTocItemReply(crtp::AsSpan(reply));
    if (!item.ok()) throw ConnectError("param TOC item " + std::to_string(id) + ": " + item.error().message);
    params[item.value().group + "." + item.value().name] = ParamInfo{item.value().id, item.value().type, item.value().read_only};
  }
  report.parameters = params.size();
  return params;
}

ConnectReport CrazyflieClient::Connect() {
  const auto started = std::chrono::steady_clock::now();
  ConnectReport report;
  const std::vector<uint8_t> token = {'s', 'k', 'y'};
  Request("link check (echo)", crtp::EncodeLinkEcho(token), [&token](const radio::Packet& p) {
    return IsPort(p, crtp::Port::kLink, crtp::kLinkEchoChannel) && std::equal(token.begin(), token.end(), p.begin() + 1, p.end());
  });
  const radio::Packet version = Request("platform protocol version", crtp::EncodeProtocolVersionRequest(),
                                        ReplyStartingWith(crtp::Port::kPlatform, crtp::kPlatformVersionChannel, {crtp::kPlatformGetProtocolVersion}));
  const auto protocol = crtp::DecodeProtocolVersionReply(crtp::AsSpan(version));
  if (!protocol.ok()) throw ConnectError("platform protocol version: " + protocol.error().message);
  report.protocol_version = protocol.value();
  const radio::Packet firmware = Request("platform firmware version", crtp::EncodeFirmwareVersionRequest(),
                                         ReplyStartingWith(crtp::Port::kPlatform, crtp::kPlatformVersionChannel, {crtp::kPlatformGetFirmwareVersion}));
  const auto tag = crtp::DecodeFirmwareVersionReply(crtp::AsSpan(firmware));
  report.firmware = tag.ok() ? tag.value() : std::string("?");

  const LogToc toc = DownloadLogToc(report);
  StartBlocks(toc, report);

  if (!options_.read_params.empty() || !options_.write_params.empty()) {
    const auto params = DownloadParamToc(report);
    for (const std::string& name : options_.read_params) {
      const auto it = params.find(name);
      if (it == params.end()) {
        report.params_missing.push_back(name);
        continue;
      }
      const radio::Packet reply = Request("param read " + name, crtp::EncodeParamReadRequest(it->second.id),
                                          ReplyStartingWith(crtp::Port::kParam, crtp::kParamReadChannel,
                                                            {static_cast<uint8_t>(it->second.id & 0xFF), static_cast<uint8_t>(it->second.id >> 8)}));
      const auto value = crtp::DecodeParamReadReply(crtp::AsSpan(reply), it->second.type);
      if (!value.ok() || value.value().status != crtp::kParamStatusOk) {
        throw ConnectError("param read " + name + ": " + (value.ok() ? "status " + std::to_string(value.value().status) : value.error().message));
      }
      report.params_read[name] = value.value().value;
    }
    for (const auto& [name, wanted] : options_.write_params) {
      const auto it = params.find(name);
      if (it == params.end()) throw ConnectError("param write " + name + ": the copter has no such parameter");
      if (it->second.read_only) throw ConnectError("param write " + name + ": read-only on the copter");
      const radio::Packet reply = Request("param write " + name, crtp::EncodeParamWrite(it->second.id, it->second.type, wanted),
                                          ReplyStartingWith(crtp::Port::kParam, crtp::kParamWriteChannel,
                                                            {static_cast<uint8_t>(it->second.id & 0xFF), static_cast<uint8_t>(it->second.id >> 8)}));
      const auto echoed = crtp::DecodeParamWriteReply(crtp::AsSpan(reply), it->second.type);
      if (!echoed.ok() || !echoed.value().found || std::abs(echoed.value().value - wanted) > 1e-6 * std::max(1.0, std::abs(wanted))) {
        throw ConnectError("param write " + name + ": the copter did not take " + std::to_string(wanted));
      }
    }
  }
  report.duration = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - started);
  return report;
}

bool CrazyflieClient::SendAttitudeSetpoint(double roll_deg, double pitch_deg, double yaw_rate_dps, uint16_t thrust) {
  uint16_t gated = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    gated = thrust_unlock_.Gate(thrust);
    ++counters_.setpoints_sent;
  }
  return SendPacket(crtp::EncodeRpytSetpoint(roll_deg, pitch_deg, yaw_rate_dps, gated));
}

bool CrazyflieClient::SendStop() {
  const bool stopped = SendPacket(crtp::EncodeStopSetpoint());
  const bool notified = SendPacket(crtp::EncodeNotifySetpointsStop(0));
  RelockThrust();
  return stopped && notified;
}

bool CrazyflieClient::SendEmergencyStop() { return SendPacket(crtp::EncodeEmergencyStop()); }

bool CrazyflieClient::SendExternalPosition(const Eigen::Vector3d& p) {
  return SendPacket(crtp::EncodeExternalPosition({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())}));
}

bool CrazyflieClient::SendExternalPose(const Eigen::Vector3d& p, const Eigen::Vector4d& q) {
  crtp::ExternalPose pose;
  pose.x_m = static_cast<float>(p.x());
  pose.y_m = static_cast<float>(p.y());
  pose.z_m = static_cast<float>(p.z());
  pose.qx = static_cast<float>(q(0));
  pose.qy = static_cast<float>(q(1));
  pose.qz = static_cast<float>(q(2));
  pose.qw = static_cast<float>(q(3));
  return SendPacket(crtp::EncodeExternalPose(pose));
}

void CrazyflieClient::RelockThrust() {
  std::lock_guard<std::mutex> lock(mutex_);
  thrust_unlock_.Relock();
}

std::optional<std::chrono::microseconds> CrazyflieClient::EchoRoundTrip(std::chrono::milliseconds timeout) {
  const uint32_t token = ++echo_token_;
  const std::vector<uint8_t> payload = {static_cast<uint8_t>(token), static_cast<uint8_t>(token >> 8),
                                        static_cast<uint8_t>(token >> 16), static_cast<uint8_t>(token >> 24)};
  const auto sent_at = std::chrono::steady_clock::now();
  if (!SendPacket(crtp::EncodeLinkEcho(payload))) return std::nullopt;
  std::unique_lock<std::mutex> lock(mutex_);
  const auto deadline = sent_at + timeout;
  while (true) {
    for (auto it = replies_.begin(); it != replies_.end(); ++it) {
      if (IsPort(*it, crtp::Port::kLink, crtp::kLinkEchoChannel) && it->size() == 1 + payload.size() &&
          std::equal(payload.begin(), payload.end(), it->begin() + 1)) {
        replies_.erase(it);
        return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - sent_at);
      }
    }
    if (changed_.wait_until(lock, deadline) == std::cv_status::timeout) return std::nullopt;
  }
}

std::optional<CopterSample> CrazyflieClient::Latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

std::optional<CopterSample> CrazyflieClient::WaitForSampleAfter(uint64_t after, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!changed_.wait_for(lock, timeout, [&] { return latest_ && latest_->index > after; })) return std::nullopt;
  return latest_;
}

ClientCounters CrazyflieClient::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

}  // namespace skyshield::crazyflie
