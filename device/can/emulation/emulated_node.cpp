#include "device/can/emulation/emulated_node.h"

#include <algorithm>

#include "core/profile/device_profile.h"

namespace hybridarm::device::can {

EmulatedNode::EmulatedNode(std::uint8_t node_id, NodeRole role, std::string device_name,
                           CanChannel& channel, BusClock& clock)
    : node_id_(node_id),
      role_(role),
      device_name_(std::move(device_name)),
      channel_(channel),
      clock_(clock) {
  // CiA 301 communication profile area; PDOs disabled (COB-ID bit 31) until the master maps them.
  define(
      0x1000, 0x00,
      {4, false, role == NodeRole::kDrive ? 0x00020192U : 0x00000000U, {}, {}});  // CiA 402 servo
  define(0x1001, 0x00, {1, false, 0, {}, {}});
  define(0x1008, 0x00, {0, false, 0, device_name_, {}});
  define(0x1017, 0x00, {2, true, 0, {}, {}});
  for (std::uint16_t i = 0; i < 4; ++i) {
    const std::uint32_t off = 0x100U * i + node_id;
    define(static_cast<std::uint16_t>(0x1400 + i), 0x01,
           {4, true, 0x80000000U | (0x200U + off), {}, {}});
    define(static_cast<std::uint16_t>(0x1400 + i), 0x02, {1, true, 255, {}, {}});
    define(static_cast<std::uint16_t>(0x1400 + i), 0x05, {2, true, 0, {}, {}});
    define(static_cast<std::uint16_t>(0x1800 + i), 0x01,
           {4, true, 0x80000000U | (0x180U + off), {}, {}});
    define(static_cast<std::uint16_t>(0x1800 + i), 0x02, {1, true, 255, {}, {}});
    for (std::uint8_t s = 0; s <= 8; ++s) {
      define(static_cast<std::uint16_t>(0x1600 + i), s,
             {static_cast<std::uint8_t>(s == 0 ? 1 : 4), true, 0, {}, {}});
      define(static_cast<std::uint16_t>(0x1A00 + i), s,
             {static_cast<std::uint8_t>(s == 0 ? 1 : 4), true, 0, {}, {}});
    }
  }
  define(0x2F00, 0x00,
         {0, true, 0, {}, {}});  // a writable domain: the target of segmented downloads
  defaults_ = od_;
}

void EmulatedNode::define(std::uint16_t index, std::uint8_t sub, OdEntry entry) {
  od_[key(index, sub)] = std::move(entry);
}

std::uint32_t EmulatedNode::value(std::uint16_t index, std::uint8_t sub) const noexcept {
  const auto it = od_.find(key(index, sub));
  return it == od_.end() ? 0 : it->second.value;
}

std::uint16_t EmulatedNode::rpdo1TimeoutMs() const noexcept {
  return static_cast<std::uint16_t>(value(0x1400, 0x05));
}

bool EmulatedNode::send(const CanFrame& frame) noexcept {
  if (silent.load(std::memory_order_relaxed)) return false;
  return channel_.send(frame) == CanSendResult::kOk;
}

void EmulatedNode::resetCommunication() {
  for (const auto& [k, e] : defaults_) {
    if ((k >> 8) >= 0x1000 && (k >> 8) < 0x2000) od_[k] = e;
  }
  rpdo_layouts_.clear();
  tpdo_layouts_.clear();
  transfer_ = Transfer::kNone;
}

bool EmulatedNode::handleNmt(const NmtRequest& r) noexcept {
  if (r.node_id != 0 && r.node_id != node_id_) return false;
  switch (r.command) {
    case NmtCommand::kResetNode:
    case NmtCommand::kResetCommunication:
      try {
        resetCommunication();
      } catch (...) {  // std::map copies may throw bad_alloc; an emulated node then stays as it was
      }
      state_ = NmtState::kBootUp;
      (void)send(
          encodeHeartbeat(node_id_, NmtState::kBootUp));  // CiA 301 7.2.8.3.3: boot-up message
      state_ = NmtState::kPreOperational;
      next_heartbeat_ns_ = 0;
      break;
    case NmtCommand::kStart:
      state_ = NmtState::kOperational;
      break;
    case NmtCommand::kStop:
      state_ = NmtState::kStopped;
      break;
    case NmtCommand::kPreOperational:
      state_ = NmtState::kPreOperational;
      break;
  }
  return true;
}

void EmulatedNode::tick() noexcept {
  const std::uint32_t period_ms = value(0x1017, 0x00);
  if (period_ms == 0) return;
  const std::int64_t now = clock_.nowNs();
  const std::int64_t period = static_cast<std::int64_t>(period_ms) * 1'000'000;
  if (next_heartbeat_ns_ == 0 || now - next_heartbeat_ns_ > 10 * period) next_heartbeat_ns_ = now;
  if (now >= next_heartbeat_ns_) {
    (void)send(encodeHeartbeat(node_id_, state_));
    next_heartbeat_ns_ += period;
  }
}

std::uint32_t EmulatedNode::checkWrite(std::uint16_t index, std::uint8_t sub,
                                       std::uint32_t v) const noexcept {
  const bool rpdo_map = index >= 0x1600 && index < 0x1604;
  const bool tpdo_map = index >= 0x1A00 && index < 0x1A04;
  if (rpdo_map || tpdo_map) {
    // CiA 301 7.4.8: the mapping may change only while the PDO is disabled.
    const std::uint16_t comm = static_cast<std::uint16_t>(index - 0x200);
    if ((value(comm, 0x01) & 0x80000000U) == 0) return kSdoAbortDeviceState;
    if (sub == 0) {
      if (v > 8) return kSdoAbortValueRange;
      unsigned bits = 0;
      for (unsigned k = 1; k <= v; ++k) bits += value(index, static_cast<std::uint8_t>(k)) & 0xFF;
      return bits > 64 ? kSdoAbortPdoLength : 0;
    }
    if (v == 0) return 0;
    const ObjectInfo* o =
        findObject(static_cast<std::uint16_t>(v >> 16), static_cast<std::uint8_t>((v >> 8) & 0xFF));
    const PdoDirection dir = rpdo_map ? PdoDirection::kRpdo : PdoDirection::kTpdo;
    if (o == nullptr || o->node != role_ || o->direction != dir || o->bits != (v & 0xFF))
      return kSdoAbortNotMappable;
  }
  return 0;
}

void EmulatedNode::rebuildPdos() {
  rpdo_layouts_.clear();
  tpdo_layouts_.clear();
  for (std::uint16_t i = 0; i < 4; ++i) {
    for (const bool rx : {true, false}) {
      const auto comm = static_cast<std::uint16_t>((rx ? 0x1400 : 0x1800) + i);
      const auto map = static_cast<std::uint16_t>((rx ? 0x1600 : 0x1A00) + i);
      const std::uint32_t cob = value(comm, 0x01);
      if ((cob & 0x80000000U) != 0) continue;
      core::PdoProfile p;
      p.cob_id = cob & 0x7FF;
      for (unsigned k = 1; k <= value(map, 0x00); ++k) {
        const std::uint32_t e = value(map, static_cast<std::uint8_t>(k));
        p.entries.push_back({static_cast<std::uint16_t>(e >> 16),
                             static_cast<std::uint8_t>((e >> 8) & 0xFF),
                             static_cast<std::uint8_t>(e & 0xFF)});
      }
      try {
        (rx ? rpdo_layouts_ : tpdo_layouts_)
            .push_back(
                makeLayout(p, role_, rx ? PdoDirection::kRpdo : PdoDirection::kTpdo, "emulated"));
      } catch (const core::ProfileError&) {  // checkWrite() refused such entries already
      }
    }
  }
}

void EmulatedNode::respond(const SdoMessage& m) noexcept {
  (void)send(encodeSdoResponse(node_id_, m));
}

void EmulatedNode::abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) noexcept {
  SdoMessage a;
  a.command = SdoCommand::kAbort;
  a.index = index;
  a.subindex = sub;
  a.abort_code = code;
  transfer_ = Transfer::kNone;
  respond(a);
}

void EmulatedNode::initiateDownload(const SdoMessage& req) {
  const auto it = od_.find(key(req.index, req.subindex));
  if (it == od_.end()) return abort(req.index, req.subindex, kSdoAbortNoObject);
  if (!it->second.writable) return abort(req.index, req.subindex, kSdoAbortReadOnly);
  if (sdo_abort_index.load(std::memory_order_relaxed) == req.index) {
    return abort(req.index, req.subindex, kSdoAbortValueRange);
  }
  OdEntry& e = it->second;
  if (req.expedited) {
    if (e.size == 0) {
      e.text.assign(req.data.begin(), req.data.begin() + req.length);
    } else {
      if (req.length != e.size) return abort(req.index, req.subindex, kSdoAbortLength);
      std::uint32_t v = 0;
      for (std::uint8_t i = 0; i < req.length; ++i)
        v |= static_cast<std::uint32_t>(req.data[i]) << (8 * i);
      if (!e.allowed.empty() &&
          std::find(e.allowed.begin(), e.allowed.end(), v) == e.allowed.end()) {
        return abort(req.index, req.subindex, kSdoAbortValueRange);
      }
      if (const std::uint32_t c = checkWrite(req.index, req.subindex, v); c != 0) {
        return abort(req.index, req.subindex, c);
      }
      // A node that acknowledges a write and keeps its old value (#16: the read-back finds it).
      if (sdo_ignore_index.load(std::memory_order_relaxed) != req.index) e.value = v;
      if (req.index == 0x1017) next_heartbeat_ns_ = 0;
      if ((req.index >= 0x1400 && req.index < 0x1404) ||
          (req.index >= 0x1800 && req.index < 0x1804)) {
        rebuildPdos();
      }
    }
    SdoMessage ok;
    ok.command = SdoCommand::kInitiateDownload;
    ok.index = req.index;
    ok.subindex = req.subindex;
    return respond(ok);
  }
  if (e.size != 0) return abort(req.index, req.subindex, kSdoAbortLength);
  transfer_ = Transfer::kDownload;
  t_index_ = req.index;
  t_sub_ = req.subindex;
  t_toggle_ = false;
  t_size_ = req.size_indicated ? req.size : 0;
  t_data_.clear();
  SdoMessage ok;
  ok.command = SdoCommand::kInitiateDownload;
  ok.index = req.index;
  ok.subindex = req.subindex;
  return respond(ok);
}

void EmulatedNode::downloadSegment(const SdoMessage& req) {
  if (transfer_ != Transfer::kDownload) return abort(0, 0, kSdoAbortCommand);
  if (req.toggle != t_toggle_) return abort(t_index_, t_sub_, kSdoAbortToggle);
  t_data_.append(req.data.begin(), req.data.begin() + req.length);
  SdoMessage ok;
  ok.command = SdoCommand::kDownloadSegment;
  ok.toggle = t_toggle_;
  t_toggle_ = !t_toggle_;
  if (req.last) {
    transfer_ = Transfer::kNone;
    if (t_size_ != 0 && t_data_.size() != t_size_) return abort(t_index_, t_sub_, kSdoAbortLength);
    od_[key(t_index_, t_sub_)].text = t_data_;
  }
  return respond(ok);
}

void EmulatedNode::initiateUpload(const SdoMessage& req) {
  const auto it = od_.find(key(req.index, req.subindex));
  if (it == od_.end()) return abort(req.index, req.subindex, kSdoAbortNoObject);
  const OdEntry& e = it->second;
  SdoMessage rsp;
  rsp.command = SdoCommand::kInitiateUpload;
  rsp.index = req.index;
  rsp.subindex = req.subindex;
  rsp.size_indicated = true;
  if (e.size != 0 || e.text.size() <= 4) {
    rsp.expedited = true;
    if (e.size != 0) {
      rsp.length = e.size;
      for (std::uint8_t i = 0; i < e.size; ++i)
        rsp.data[i] = static_cast<std::uint8_t>((e.value >> (8 * i)) & 0xFF);
    } else {
      rsp.length = static_cast<std::uint8_t>(e.text.size());
      for (std::size_t i = 0; i < e.text.size(); ++i)
        rsp.data[i] = static_cast<std::uint8_t>(e.text[i]);
    }
    return respond(rsp);
  }
  transfer_ = Transfer::kUpload;
  t_index_ = req.index;
  t_sub_ = req.subindex;
  t_toggle_ = false;
  t_data_ = e.text;
  t_pos_ = 0;
  rsp.size = static_cast<std::uint32_t>(e.text.size());
  return respond(rsp);
}

void EmulatedNode::uploadSegment(const SdoMessage& req) {
  if (transfer_ != Transfer::kUpload) return abort(0, 0, kSdoAbortCommand);
  if (req.toggle != t_toggle_) return abort(t_index_, t_sub_, kSdoAbortToggle);
  SdoMessage seg;
  seg.command = SdoCommand::kUploadSegment;
  seg.toggle = t_toggle_;
  const std::size_t n = t_data_.size() - t_pos_ < 7 ? t_data_.size() - t_pos_ : 7;
  seg.length = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) seg.data[i] = static_cast<std::uint8_t>(t_data_[t_pos_ + i]);
  t_pos_ += n;
  seg.last = t_pos_ >= t_data_.size();
  if (seg.last) transfer_ = Transfer::kNone;
  t_toggle_ = !t_toggle_;
  return respond(seg);
}

void EmulatedNode::handleSdo(const CanFrame& frame) noexcept {
  if (sdo_silent.load(std::memory_order_relaxed) || state_ == NmtState::kStopped) return;
  const auto req = decodeSdoRequest(frame);
  if (!req) {
    abort(0, 0, kSdoAbortCommand);
    return;
  }
  try {
    switch (req->command) {
      case SdoCommand::kAbort:
        transfer_ = Transfer::kNone;
        return;
      case SdoCommand::kInitiateDownload:
        return initiateDownload(*req);
      case SdoCommand::kDownloadSegment:
        return downloadSegment(*req);
      case SdoCommand::kInitiateUpload:
        return initiateUpload(*req);
      case SdoCommand::kUploadSegment:
        return uploadSegment(*req);
    }
  } catch (...) {  // allocation failure in the dictionary: the CiA 301 answer for it
    abort(req->index, req->subindex, 0x05040005);
  }
}

}  // namespace hybridarm::device::can
