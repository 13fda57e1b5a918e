#include "device/can/transport/candump_log.h"

#include <linux/can.h>

#include <charconv>
#include <limits>
#include <stdexcept>

namespace hybridarm::device::can {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";
constexpr std::size_t kMaxInterfaceChars = 15;  // IFNAMSIZ - 1 (<net/if.h>)

int hexValue(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool validInterface(std::string_view name) noexcept {
  if (name.empty() || name.size() > kMaxInterfaceChars) return false;
  for (char c : name) {
    if (c <= ' ' || c == 0x7F || c == '(' || c == ')' || c == '#') return false;
  }
  return true;
}

// Why `frame` cannot be written, or nullptr.
const char* unwritable(const CanFrame& frame, std::string_view interface) noexcept {
  if (frame.dlc > CAN_MAX_DLEN) return "dlc is greater than 8";
  if (!validInterface(interface)) return "the interface name is empty, too long or has blanks";
  if (frame.timestamp_ns < 0) return "the time is negative";
  if ((frame.flags & CanFrame::kError) != 0) {
    if ((frame.id & ~CAN_ERR_MASK) != 0) return "error class bits exceed CAN_ERR_MASK";
  } else if ((frame.flags & CanFrame::kExtended) != 0) {
    if (frame.id > CAN_EFF_MASK) return "a 29-bit identifier exceeds 0x1FFFFFFF";
  } else if (frame.id > CAN_SFF_MASK) {
    return "an 11-bit identifier exceeds 0x7FF";
  }
  return nullptr;
}

}  // namespace

std::size_t formatCandumpLine(const CanFrame& frame, std::string_view interface,
                              std::span<char, kCandumpLineMax> out) noexcept {
  if (unwritable(frame, interface) != nullptr) return 0;
  std::size_t n = 0;
  auto put = [&](char c) { out[n++] = c; };
  auto put_hex = [&](std::uint32_t v, int digits) {
    for (int i = digits - 1; i >= 0; --i) put(kHex[(v >> (4 * i)) & 0xF]);
  };
  const auto seconds = static_cast<std::uint64_t>(frame.timestamp_ns / 1'000'000'000);
  const auto micros = static_cast<std::uint32_t>((frame.timestamp_ns % 1'000'000'000) / 1000);
  put('(');
  // candump prints seconds with at least 10 digits (%010lu).
  char digits[20];
  auto [end, ec] = std::to_chars(digits, digits + sizeof(digits), seconds);
  (void)ec;
  const auto len = static_cast<std::size_t>(end - digits);
  for (std::size_t i = len; i < 10; ++i) put('0');
  for (char* p = digits; p != end; ++p) put(*p);
  put('.');
  for (std::uint32_t div = 100000; div > 0; div /= 10)
    put(static_cast<char>('0' + (micros / div) % 10));
  put(')');
  put(' ');
  for (char c : interface) put(c);
  put(' ');
  if ((frame.flags & CanFrame::kError) != 0) {
    put_hex(frame.id | CAN_ERR_FLAG, 8);
  } else if ((frame.flags & CanFrame::kExtended) != 0) {
    put_hex(frame.id, 8);
  } else {
    put_hex(frame.id, 3);
  }
  put('#');
  if ((frame.flags & CanFrame::kRemote) != 0 && (frame.flags & CanFrame::kError) == 0) {
    put('R');
    // can-utils writes the requested length after the R when it is not zero.
    if (frame.dlc > 0) put(static_cast<char>('0' + frame.dlc));
  } else {
    for (std::size_t i = 0; i < frame.dlc; ++i) put_hex(frame.data[i], 2);
  }
  return n;
}

std::string formatCandumpLine(const CanFrame& frame, std::string_view interface) {
  if (const char* why = unwritable(frame, interface)) {
    throw std::invalid_argument(std::string("cannot write a candump line: ") + why);
  }
  std::array<char, kCandumpLineMax> buf{};
  const std::size_t n = formatCandumpLine(frame, interface, buf);
  return std::string(buf.data(), n);
}

namespace {

// The parts of a candump line. Each returns why the part is wrong, or "" and fills its output.

std::string parseTime(std::string_view time, std::int64_t& out_ns) {
  const std::size_t dot = time.find('.');
  if (dot == std::string_view::npos || dot == 0) {
    return "the time '" + std::string(time) + "' is not <seconds>.<6 digits>";
  }
  const std::string_view sec_text = time.substr(0, dot);
  const std::string_view usec_text = time.substr(dot + 1);
  if (usec_text.size() != 6)
    return "the time '" + std::string(time) + "' must have exactly 6 decimals";
  const auto digits = [](std::string_view t) {
    return t.find_first_not_of("0123456789") == std::string_view::npos;
  };
  if (!digits(sec_text) || !digits(usec_text))
    return "the time '" + std::string(time) + "' is not a number";
  std::uint64_t seconds = 0;
  std::uint32_t micros = 0;
  auto sr = std::from_chars(sec_text.data(), sec_text.data() + sec_text.size(), seconds);
  std::from_chars(usec_text.data(), usec_text.data() + usec_text.size(), micros);
  constexpr std::uint64_t kMaxSeconds =
      static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max() / 1'000'000'000) - 1;
  if (sr.ec != std::errc() || seconds > kMaxSeconds)
    return "the time '" + std::string(time) + "' is out of range";
  out_ns =
      static_cast<std::int64_t>(seconds) * 1'000'000'000 + static_cast<std::int64_t>(micros) * 1000;
  return {};
}

std::string parseIdentifier(std::string_view id_text, CanFrame& f) {
  if (id_text.size() != 3 && id_text.size() != 8) {
    return "the identifier '" + std::string(id_text) +
           "' must have 3 hex digits (11-bit) or 8 (29-bit)";
  }
  std::uint32_t id = 0;
  for (char c : id_text) {
    const int v = hexValue(c);
    if (v < 0) return "the identifier '" + std::string(id_text) + "' is not hexadecimal";
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  if (id_text.size() == 3) {
    if (id > CAN_SFF_MASK) return "the 11-bit identifier " + std::string(id_text) + " exceeds 7FF";
    f.id = id;
  } else if ((id & CAN_ERR_FLAG) != 0) {
    if ((id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0) {
      return "the error frame identifier " + std::string(id_text) +
             " also has the extended or remote flag";
    }
    f.flags = CanFrame::kError;
    f.id = id & CAN_ERR_MASK;
  } else if (id > CAN_EFF_MASK) {
    return "the 29-bit identifier " + std::string(id_text) + " exceeds 1FFFFFFF";
  } else {
    f.flags = CanFrame::kExtended;
    f.id = id;
  }
  return {};
}

std::string parseData(std::string_view data_text, CanFrame& f) {
  if (!data_text.empty() && (data_text.front() == 'R' || data_text.front() == 'r')) {
    if ((f.flags & CanFrame::kError) != 0) return "an error frame cannot be a remote frame";
    f.flags |= CanFrame::kRemote;
    if (data_text.size() > 2 ||
        (data_text.size() == 2 && (data_text[1] < '0' || data_text[1] > '8'))) {
      return "a remote frame is 'R' with an optional length digit 0..8, not '" +
             std::string(data_text) + "'";
    }
    f.dlc = data_text.size() == 2 ? static_cast<std::uint8_t>(data_text[1] - '0') : 0;
    return {};
  }
  if (data_text.size() % 2 != 0)
    return "the data '" + std::string(data_text) + "' has an odd number of hex digits";
  if (data_text.size() > 16)
    return "the data '" + std::string(data_text) + "' is longer than 8 bytes";
  for (std::size_t i = 0; i < data_text.size(); i += 2) {
    const int hi = hexValue(data_text[i]);
    const int lo = hexValue(data_text[i + 1]);
    if (hi < 0 || lo < 0) return "the data '" + std::string(data_text) + "' is not hexadecimal";
    f.data[i / 2] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  f.dlc = static_cast<std::uint8_t>(data_text.size() / 2);
  return {};
}

/// "<id>#<data>": the frame's identifier, flags and payload.
std::string parseFrame(std::string_view frame_text, CanFrame& f) {
  if (frame_text.find_first_of(" \t\r") != std::string_view::npos) {
    return "unexpected blank or extra field after the frame";
  }
  const std::size_t hash = frame_text.find('#');
  if (hash == std::string_view::npos)
    return "the frame '" + std::string(frame_text) + "' has no '#'";
  const std::string_view data_text = frame_text.substr(hash + 1);
  if (!data_text.empty() && data_text.front() == '#')
    return "CAN FD frames ('##') are not supported";
  if (std::string why = parseIdentifier(frame_text.substr(0, hash), f); !why.empty()) return why;
  return parseData(data_text, f);
}

}  // namespace

CandumpLineResult parseCandumpLine(std::string_view line) {
  CandumpLineResult r;
  auto fail = [&](std::string why) {
    r.error = std::move(why);
    return std::move(r);
  };
  if (line.empty() || line.front() != '(') return fail("expected '(' and the time at the start");
  const std::size_t close = line.find(')');
  if (close == std::string_view::npos) return fail("the time has no closing ')'");
  CanFrame f;
  if (std::string why = parseTime(line.substr(1, close - 1), f.timestamp_ns); !why.empty()) {
    return fail(std::move(why));
  }
  std::string_view rest = line.substr(close + 1);
  if (rest.size() < 2 || rest.front() != ' ' || rest[1] == ' ') {
    return fail("expected one space after the time");
  }
  rest.remove_prefix(1);
  const std::size_t space = rest.find(' ');
  if (space == std::string_view::npos)
    return fail("expected '<interface> <id>#<data>' after the time");
  const std::string_view interface = rest.substr(0, space);
  if (!validInterface(interface)) {
    return fail("the interface name '" + std::string(interface) +
                "' is not 1 to 15 characters without blanks");
  }
  if (std::string why = parseFrame(rest.substr(space + 1), f); !why.empty())
    return fail(std::move(why));
  r.record = CandumpRecord{f, std::string(interface)};
  return r;
}

CandumpLogResult parseCandumpLog(std::string_view text) {
  CandumpLogResult result;
  std::size_t line_no = 0;
  while (!text.empty()) {
    ++line_no;
    const std::size_t nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    CandumpLineResult parsed = parseCandumpLine(line);
    if (!parsed.record) {
      result.error = "line " + std::to_string(line_no) + ": " + parsed.error;
      result.records.clear();
      return result;
    }
    result.records.push_back(std::move(*parsed.record));
  }
  return result;
}

std::size_t replay(std::span<const CandumpRecord> records,
                   const std::function<void(const CandumpRecord&)>& sink) {
  for (const CandumpRecord& r : records) sink(r);
  return records.size();
}

std::string replayCandumpLog(std::string_view text,
                             const std::function<void(const CandumpRecord&)>& sink) {
  CandumpLogResult parsed = parseCandumpLog(text);
  if (!parsed.ok()) return parsed.error;
  replay(parsed.records, sink);
  return {};
}

}  // namespace hybridarm::device::can
