#include "device/can/canopen/sdo_client.h"

#include <cstdio>

namespace hybridarm::device::can {

std::string SdoResult::message() const {
  char code[16];
  std::snprintf(code, sizeof code, "0x%08X", abort_code);
  switch (status) {
    case SdoStatus::kOk:
      return "ok";
    case SdoStatus::kAbort:
      return std::string("SDO abort ") + code + " (" + std::string(sdoAbortText(abort_code)) + ")";
    case SdoStatus::kTimeout:
      return "SDO timeout: no response from the node";
    case SdoStatus::kProtocolError:
      return "SDO protocol error: " + detail;
    case SdoStatus::kIoError:
      return "SDO failed: the CAN channel reported an error";
  }
  return "SDO failed";
}

SdoResult SdoClient::abortWith(std::uint16_t index, std::uint8_t sub, std::uint32_t code,
                               SdoStatus status, std::string detail) {
  SdoMessage a;
  a.command = SdoCommand::kAbort;
  a.index = index;
  a.subindex = sub;
  a.abort_code = code;
  (void)link_.send(encodeSdoRequest(node_id_, a));  // best effort: the transfer is lost anyway
  return SdoResult{status, code, std::move(detail)};
}

SdoResult SdoClient::exchange(const SdoMessage& request, SdoMessage& response) {
  if (!link_.send(encodeSdoRequest(node_id_, request)))
    return {SdoStatus::kIoError, 0, "send failed"};
  const std::uint32_t id = kSdoTxBase + node_id_;
  CanFrame f;
  const bool got = link_.waitFor(
      timeout_ns_, [id](const CanFrame& c) { return c.id == id && c.flags == 0; }, f);
  if (!got) {
    if (link_.ioError()) return {SdoStatus::kIoError, 0, "receive failed"};
    return abortWith(request.index, request.subindex, kSdoAbortTimeout, SdoStatus::kTimeout, "");
  }
  const auto m = decodeSdoResponse(f);
  if (!m) {
    return abortWith(
        request.index, request.subindex, kSdoAbortCommand, SdoStatus::kProtocolError,
        "a response that is not a valid SDO frame (DLC " + std::to_string(f.dlc) + ")");
  }
  if (m->command == SdoCommand::kAbort) return {SdoStatus::kAbort, m->abort_code, ""};
  response = *m;
  return {};
}

SdoResult SdoClient::download(std::uint16_t index, std::uint8_t sub,
                              std::span<const std::uint8_t> data) {
  SdoMessage req;
  req.command = SdoCommand::kInitiateDownload;
  req.index = index;
  req.subindex = sub;
  req.size_indicated = true;
  if (data.size() <= 4) {
    req.expedited = true;
    req.length = static_cast<std::uint8_t>(data.size());
    for (std::size_t i = 0; i < data.size(); ++i) req.data[i] = data[i];
  } else {
    req.size = static_cast<std::uint32_t>(data.size());
  }
  SdoMessage rsp;
  SdoResult r = exchange(req, rsp);
  if (!r.ok()) return r;
  if (rsp.command != SdoCommand::kInitiateDownload || rsp.index != index || rsp.subindex != sub) {
    return abortWith(index, sub, kSdoAbortCommand, SdoStatus::kProtocolError,
                     "unexpected answer to initiate download");
  }
  if (req.expedited) return {};
  bool toggle = false;
  for (std::size_t pos = 0; pos < data.size();) {
    SdoMessage seg;
    seg.command = SdoCommand::kDownloadSegment;
    seg.toggle = toggle;
    const std::size_t n = data.size() - pos < 7 ? data.size() - pos : 7;
    seg.length = static_cast<std::uint8_t>(n);
    for (std::size_t i = 0; i < n; ++i) seg.data[i] = data[pos + i];
    pos += n;
    seg.last = pos == data.size();
    seg.index = index;
    seg.subindex = sub;
    r = exchange(seg, rsp);
    if (!r.ok()) return r;
    if (rsp.command != SdoCommand::kDownloadSegment) {
      return abortWith(index, sub, kSdoAbortCommand, SdoStatus::kProtocolError,
                       "unexpected answer to a download segment");
    }
    if (rsp.toggle != toggle)
      return abortWith(index, sub, kSdoAbortToggle, SdoStatus::kProtocolError,
                       "toggle bit not alternated");
    toggle = !toggle;
  }
  return {};
}

SdoResult SdoClient::upload(std::uint16_t index, std::uint8_t sub, std::vector<std::uint8_t>& out) {
  out.clear();
  SdoMessage req;
  req.command = SdoCommand::kInitiateUpload;
  req.index = index;
  req.subindex = sub;
  SdoMessage rsp;
  SdoResult r = exchange(req, rsp);
  if (!r.ok()) return r;
  if (rsp.command != SdoCommand::kInitiateUpload || rsp.index != index || rsp.subindex != sub) {
    return abortWith(index, sub, kSdoAbortCommand, SdoStatus::kProtocolError,
                     "unexpected answer to initiate upload");
  }
  if (rsp.expedited) {
    out.assign(rsp.data.begin(), rsp.data.begin() + rsp.length);
    return {};
  }
  constexpr std::uint32_t kMaxUpload = 4096;  // our objects are short; a larger size is an error
  if (rsp.size_indicated && rsp.size > kMaxUpload) {
    return abortWith(index, sub, kSdoAbortGeneral, SdoStatus::kProtocolError,
                     "the node announces " + std::to_string(rsp.size) + " bytes, more than " +
                         std::to_string(kMaxUpload));
  }
  const bool sized = rsp.size_indicated;
  const std::uint32_t announced = rsp.size;
  bool toggle = false;
  for (;;) {
    SdoMessage seg;
    seg.command = SdoCommand::kUploadSegment;
    seg.toggle = toggle;
    seg.index = index;
    seg.subindex = sub;
    r = exchange(seg, rsp);
    if (!r.ok()) return r;
    if (rsp.command != SdoCommand::kUploadSegment) {
      return abortWith(index, sub, kSdoAbortCommand, SdoStatus::kProtocolError,
                       "unexpected answer to an upload segment");
    }
    if (rsp.toggle != toggle)
      return abortWith(index, sub, kSdoAbortToggle, SdoStatus::kProtocolError,
                       "toggle bit not alternated");
    out.insert(out.end(), rsp.data.begin(), rsp.data.begin() + rsp.length);
    if (out.size() > kMaxUpload) {
      return abortWith(index, sub, kSdoAbortGeneral, SdoStatus::kProtocolError,
                       "upload longer than 4096 bytes");
    }
    if (rsp.last) break;
    toggle = !toggle;
  }
  if (sized && out.size() != announced) {
    return {SdoStatus::kProtocolError, 0,
            "the node announced " + std::to_string(announced) + " bytes and sent " +
                std::to_string(out.size())};
  }
  return {};
}

SdoResult SdoClient::writeU8(std::uint16_t index, std::uint8_t sub, std::uint8_t v) {
  const std::uint8_t b[1] = {v};
  return download(index, sub, b);
}
SdoResult SdoClient::writeU16(std::uint16_t index, std::uint8_t sub, std::uint16_t v) {
  const std::uint8_t b[2] = {static_cast<std::uint8_t>(v & 0xFF),
                             static_cast<std::uint8_t>(v >> 8)};
  return download(index, sub, b);
}
SdoResult SdoClient::writeU32(std::uint16_t index, std::uint8_t sub, std::uint32_t v) {
  const std::uint8_t b[4] = {
      static_cast<std::uint8_t>(v & 0xFF), static_cast<std::uint8_t>((v >> 8) & 0xFF),
      static_cast<std::uint8_t>((v >> 16) & 0xFF), static_cast<std::uint8_t>(v >> 24)};
  return download(index, sub, b);
}

SdoResult SdoClient::readU32(std::uint16_t index, std::uint8_t sub, std::uint32_t& v) {
  std::vector<std::uint8_t> b;
  SdoResult r = upload(index, sub, b);
  if (!r.ok()) return r;
  if (b.empty() || b.size() > 4) {
    return {SdoStatus::kProtocolError, 0, "expected 1 to 4 bytes, got " + std::to_string(b.size())};
  }
  v = 0;
  for (std::size_t i = 0; i < b.size(); ++i) v |= static_cast<std::uint32_t>(b[i]) << (8 * i);
  return {};
}

}  // namespace hybridarm::device::can
