#include "device/can/transport/dbc.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

#include "device/can/transport/dbc_cursor.h"

namespace hybridarm::device::can {
namespace {

using dbc_detail::Cursor;
using dbc_detail::isBlank;

constexpr std::uint32_t kDbcExtendedBit = 0x80000000U;
constexpr std::uint32_t kEffMask = 0x1FFFFFFFU;
constexpr std::uint32_t kSffMask = 0x7FFU;
// Vector's pseudo-message holding signals not yet placed in a frame (id 0xC0000000); not a frame.
constexpr std::uint32_t kIndependentSignalsId = 0xC0000000U;
constexpr std::string_view kNoNode = "Vector__XXX";

// Statements we recognise and skip: each ends with ';'.
constexpr std::array<std::string_view, 19> kSkipped = {
    "BA_DEF_",    "BA_DEF_DEF_",    "BA_",        "BA_DEF_REL_",   "BA_REL_",  "BA_DEF_DEF_REL_",
    "BA_SGTYPE_", "BA_DEF_SGTYPE_", "VAL_TABLE_", "BO_TX_BU_",     "EV_",      "ENVVAR_DATA_",
    "SGTYPE_",    "SGTYPE_VAL_",    "SIG_GROUP_", "SIG_TYPE_REF_", "CAT_DEF_", "CAT_",
    "FILTER",
};

struct ParseError {
  std::size_t line;
  std::string what;
};

std::string quote(std::string_view s) { return "'" + std::string(s) + "'"; }

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  DbcParseResult run() {
    DbcParseResult result;
    try {
      parseAll();
      validate();
      result.dbc = std::move(dbc_);
    } catch (const ParseError& e) {
      result.error = "line " + std::to_string(e.line) + ": " + e.what;
    }
    return result;
  }

 private:
  [[noreturn]] void fail(std::string what) const { throw ParseError{line_, std::move(what)}; }

  bool nextLine(std::string_view& line) {
    if (offset_ >= text_.size()) return false;
    const std::size_t nl = text_.find('\n', offset_);
    const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
    line = text_.substr(offset_, end - offset_);
    offset_ = nl == std::string_view::npos ? text_.size() : nl + 1;
    ++line_;
    return true;
  }

  // The statement that starts on `first` and ends at the first ';' outside a string.
  std::string_view statementUntilSemicolon(std::string_view first, std::string_view keyword) {
    const std::size_t start = static_cast<std::size_t>(first.data() - text_.data());
    const std::size_t start_line = line_;
    bool in_string = false;
    for (std::size_t i = start; i < text_.size(); ++i) {
      const char c = text_[i];
      if (c == '\n') ++line_;
      if (c == '"') in_string = !in_string;
      if (c == ';' && !in_string) {
        const std::size_t nl = text_.find('\n', i);
        offset_ = nl == std::string_view::npos ? text_.size() : nl + 1;
        if (!Cursor(text_.substr(i + 1, (nl == std::string_view::npos ? text_.size() : nl) - i - 1))
                 .atEnd()) {
          fail("unexpected text after the ';' of " + std::string(keyword));
        }
        // line_ counted the newlines up to ';'; nextLine() counts the one ending this line.
        return text_.substr(start, i - start);
      }
    }
    line_ = start_line;
    fail(std::string(keyword) + " is not terminated by ';'" +
         (in_string ? " (unclosed string)" : ""));
  }

  void parseAll() {
    std::string_view line;
    bool in_ns = false;
    while (nextLine(line)) {
      Cursor c(line);
      if (c.atEnd()) continue;
      if (in_ns && isBlank(line.front())) continue;  // NS_ lists symbols, indented
      in_ns = false;
      if (c.rest().substr(0, 2) == "//") continue;
      const auto keyword = c.identifier();
      if (!keyword) fail("expected a keyword, found " + quote(c.rest().substr(0, 20)));
      const std::string_view k = *keyword;
      if (k != "SG_") current_ = nullptr;
      if (k == "VERSION") {
        auto v = c.quoted();
        if (!v) fail("VERSION needs a quoted string");
        dbc_.version = *v;
        expectEnd(c, "VERSION");
      } else if (k == "NS_") {
        if (!c.consume(':')) fail("NS_ needs ':'");
        in_ns = true;
      } else if (k == "BS_") {
        if (!c.consume(':')) fail("BS_ needs ':'");
      } else if (k == "BU_") {
        if (!c.consume(':')) fail("BU_ needs ':'");
        while (!c.atEnd()) {
          auto n = c.identifier();
          if (!n) fail("BU_: " + quote(c.rest()) + " is not a node name");
          if (std::find(dbc_.nodes.begin(), dbc_.nodes.end(), *n) != dbc_.nodes.end()) {
            fail("BU_: node " + quote(*n) + " is listed twice");
          }
          dbc_.nodes.emplace_back(*n);
        }
      } else if (k == "BO_") {
        parseMessage(c);
      } else if (k == "SG_") {
        parseSignal(c);
      } else if (k == "CM_") {
        const std::size_t at = line_;
        parseComment(statementUntilSemicolon(line, k), at);
      } else if (k == "VAL_") {
        const std::size_t at = line_;
        parseValues(statementUntilSemicolon(line, k), at);
      } else if (k == "SIG_VALTYPE_") {
        // Skipping it would decode IEEE floats as integers: refuse instead.
        fail("float signals (SIG_VALTYPE_) are not supported");
      } else if (k == "SG_MUL_VAL_") {
        fail("extended multiplexing (SG_MUL_VAL_) is not supported");
      } else if (std::find(kSkipped.begin(), kSkipped.end(), k) != kSkipped.end()) {
        statementUntilSemicolon(line, k);
      } else {
        fail("unknown keyword " + quote(k));
      }
    }
  }

  void expectEnd(Cursor& c, std::string_view what) {
    if (!c.atEnd()) fail("unexpected " + quote(c.rest()) + " after " + std::string(what));
  }

  void parseMessage(Cursor& c) {
    const auto raw_id = c.unsignedInt();
    if (!raw_id || *raw_id > 0xFFFFFFFFULL)
      fail("BO_ needs a message identifier (a decimal number)");
    const auto name = c.identifier();
    if (!name) fail("BO_ " + std::to_string(*raw_id) + " needs a message name");
    if (!c.consume(':')) fail("BO_ " + std::string(*name) + " needs ':' after its name");
    const auto dlc = c.unsignedInt();
    if (!dlc) fail("BO_ " + std::string(*name) + " needs a length in bytes");
    if (*dlc > 8) {
      fail("BO_ " + std::string(*name) + ": length " + std::to_string(*dlc) +
           " is more than 8 bytes (CAN FD is not supported)");
    }
    const auto tx = c.identifier();
    if (!tx) fail("BO_ " + std::string(*name) + " needs a transmitting node");
    expectEnd(c, "BO_ " + std::string(*name));
    const auto id32 = static_cast<std::uint32_t>(*raw_id);
    if (id32 == kIndependentSignalsId) {
      skip_signals_ = true;
      return;
    }
    skip_signals_ = false;
    DbcMessage m;
    m.line = line_;
    m.name = *name;
    m.dlc = static_cast<std::uint8_t>(*dlc);
    m.transmitter = *tx;
    if ((id32 & kDbcExtendedBit) != 0) {
      m.extended = true;
      m.id = id32 & ~kDbcExtendedBit;
      if (m.id > kEffMask) {
        fail("BO_ " + m.name + ": identifier " + std::to_string(id32) +
             " has bit 31 set (29-bit) but does not fit 29 bits");
      }
    } else {
      m.id = id32;
      if (m.id > kSffMask) {
        fail("BO_ " + m.name + ": identifier " + std::to_string(id32) +
             " does not fit 11 bits (a 29-bit identifier needs bit 31 set: id + 2147483648)");
      }
    }
    if (dbc_.message(m.id, m.extended) != nullptr) {
      fail("BO_ " + m.name + ": identifier " + std::to_string(m.id) + " is already used by " +
           dbc_.message(m.id, m.extended)->name);
    }
    if (dbc_.message(m.name) != nullptr) fail("BO_ " + m.name + ": the name is already used");
    dbc_.messages.push_back(std::move(m));
    current_ = &dbc_.messages.back();
  }

  void parseSignal(Cursor& c) {
    if (current_ == nullptr && !skip_signals_) fail("SG_ outside a message (it must follow BO_)");
    const auto name = c.identifier();
    if (!name) fail("SG_ needs a signal name");
    const std::string sig = "signal " + std::string(*name);
    if (!c.consume(':')) {
      if (c.peek() == 'M' || c.peek() == 'm') fail(sig + ": multiplexed signals are not supported");
      fail(sig + " needs ':' after its name");
    }
    DbcSignal s;
    s.line = line_;
    s.name = *name;
    parseLayout(c, sig, s);
    parseScaling(c, sig, s);
    auto unit = c.quoted();
    if (!unit) fail(sig + " needs a quoted unit (\"\" for none)");
    s.unit = *unit;
    do {
      auto r = c.identifier();
      if (!r) fail(sig + ": expected receiving node names, found " + quote(c.rest()));
      s.receivers.emplace_back(*r);
    } while (c.consume(','));
    expectEnd(c, sig);
    if (skip_signals_) return;
    if (current_->signal(s.name) != nullptr) {
      fail(sig + " is defined twice in message " + current_->name);
    }
    if (!signalFits(s, current_->dlc * 8U)) {
      fail(sig + " (start " + std::to_string(s.start_bit) + ", " + std::to_string(s.length) +
           " bits, " + (s.little_endian ? "intel" : "motorola") + ") does not fit in message " +
           current_->name + "'s " + std::to_string(current_->dlc) + " bytes");
    }
    current_->signals.push_back(std::move(s));
  }

  /// "<start bit>|<length>@<byte order><sign>".
  void parseLayout(Cursor& c, const std::string& sig, DbcSignal& s) {
    const auto start = c.unsignedInt();
    if (!start || !c.consume('|')) fail(sig + " needs <start bit>|<length>");
    const auto length = c.unsignedInt();
    if (!length || !c.consume('@')) fail(sig + " needs <start bit>|<length>@<byte order><sign>");
    if (c.consumeImmediate('1')) {
      s.little_endian = true;
    } else if (c.consumeImmediate('0')) {
      s.little_endian = false;
    } else {
      fail(sig + ": the byte order after '@' must be 1 (intel) or 0 (motorola)");
    }
    if (c.consumeImmediate('+')) {
      s.is_signed = false;
    } else if (c.consumeImmediate('-')) {
      s.is_signed = true;
    } else {
      fail(sig + ": the byte order must be followed by '+' (unsigned) or '-' (signed)");
    }
    if (*start > 63) fail(sig + ": start bit " + std::to_string(*start) + " is beyond bit 63");
    if (*length < 1 || *length > 64)
      fail(sig + ": length " + std::to_string(*length) + " is not 1..64 bits");
    s.start_bit = static_cast<std::uint32_t>(*start);
    s.length = static_cast<std::uint32_t>(*length);
  }

  /// "(<factor>,<offset>) [<min>|<max>]".
  void parseScaling(Cursor& c, const std::string& sig, DbcSignal& s) {
    if (!c.consume('(')) fail(sig + " needs (<factor>,<offset>)");
    const auto factor = c.number();
    if (!factor || !c.consume(',')) fail(sig + ": the factor is not a number");
    const auto offset = c.number();
    if (!offset || !c.consume(')')) fail(sig + ": the offset is not a number");
    if (*factor == 0.0) fail(sig + ": the factor is zero");
    s.factor = *factor;
    s.offset = *offset;
    if (!c.consume('[')) fail(sig + " needs [<min>|<max>]");
    const auto mn = c.number();
    if (!mn || !c.consume('|')) fail(sig + ": the minimum is not a number");
    const auto mx = c.number();
    if (!mx || !c.consume(']')) fail(sig + ": the maximum is not a number");
    if (*mn > *mx) fail(sig + ": the minimum is greater than the maximum");
    s.minimum = *mn;
    s.maximum = *mx;
  }

  DbcMessage* messageForId(std::uint64_t raw_id, std::string_view what) {
    const auto id32 = static_cast<std::uint32_t>(raw_id);
    const bool ext = (id32 & kDbcExtendedBit) != 0;
    const DbcMessage* m = dbc_.message(ext ? id32 & ~kDbcExtendedBit : id32, ext);
    if (m == nullptr || raw_id > 0xFFFFFFFFULL) {
      fail(std::string(what) + " refers to message " + std::to_string(raw_id) +
           ", which no BO_ defines");
    }
    return const_cast<DbcMessage*>(m);
  }

  DbcSignal* signalOf(DbcMessage* m, std::string_view sig, std::string_view what) {
    const DbcSignal* s = m->signal(sig);
    if (s == nullptr) {
      fail(std::string(what) + " refers to signal " + quote(sig) + ", which message " + m->name +
           " does not have");
    }
    return const_cast<DbcSignal*>(s);
  }

  void parseComment(std::string_view statement, std::size_t at) {
    const std::size_t end_line = line_;
    line_ = at;
    Cursor c(statement);
    c.identifier();  // CM_
    std::string* target = nullptr;
    std::string ignored;
    if (c.peek() == '"') {
      target = &ignored;  // a comment on the whole network
    } else {
      const auto kind = c.identifier();
      if (!kind) fail("CM_ needs BU_, BO_, SG_, EV_ or a quoted text");
      if (*kind == "BO_") {
        const auto id = c.unsignedInt();
        if (!id) fail("CM_ BO_ needs a message identifier");
        target = &messageForId(*id, "CM_ BO_")->comment;
      } else if (*kind == "SG_") {
        const auto id = c.unsignedInt();
        if (!id) fail("CM_ SG_ needs a message identifier");
        DbcMessage* m = messageForId(*id, "CM_ SG_");
        const auto sig = c.identifier();
        if (!sig) fail("CM_ SG_ needs a signal name");
        target = &signalOf(m, *sig, "CM_ SG_")->comment;
      } else if (*kind == "BU_" || *kind == "EV_") {
        const auto n = c.identifier();
        if (!n) fail("CM_ " + std::string(*kind) + " needs a name");
        target = &ignored;
      } else {
        fail("CM_ " + quote(*kind) + ": expected BU_, BO_, SG_ or EV_");
      }
    }
    auto text = c.quoted();
    if (!text) fail("CM_ needs a quoted comment");
    expectEnd(c, "CM_");
    *target = *text;
    line_ = end_line;
  }

  void parseValues(std::string_view statement, std::size_t at) {
    const std::size_t end_line = line_;
    line_ = at;
    Cursor c(statement);
    c.identifier();  // VAL_
    if (c.peek() < '0' || c.peek() > '9') {
      line_ = end_line;  // VAL_ of an environment variable
      return;
    }
    const auto id = c.unsignedInt();
    DbcMessage* m = messageForId(*id, "VAL_");
    const auto sig = c.identifier();
    if (!sig) fail("VAL_ needs a signal name");
    DbcSignal* s = signalOf(m, *sig, "VAL_");
    s->value_names.clear();
    while (!c.atEnd()) {
      const auto v = c.signedInt();
      if (!v) fail("VAL_ " + std::string(*sig) + ": expected a value, found " + quote(c.rest()));
      auto text = c.quoted();
      if (!text)
        fail("VAL_ " + std::string(*sig) + ": value " + std::to_string(*v) +
             " needs a quoted name");
      s->value_names.push_back({*v, *text});
    }
    line_ = end_line;
  }

  void validate() {
    auto known = [&](const std::string& node) {
      return node == kNoNode ||
             std::find(dbc_.nodes.begin(), dbc_.nodes.end(), node) != dbc_.nodes.end();
    };
    for (const DbcMessage& m : dbc_.messages) {
      if (!known(m.transmitter)) {
        line_ = m.line;
        fail("BO_ " + m.name + ": transmitter " + quote(m.transmitter) + " is not a node of BU_");
      }
      for (const DbcSignal& s : m.signals) {
        for (const std::string& r : s.receivers) {
          if (!known(r)) {
            line_ = s.line;
            fail("signal " + s.name + ": receiver " + quote(r) + " is not a node of BU_");
          }
        }
      }
    }
  }

  std::string_view text_;
  std::size_t offset_ = 0;
  std::size_t line_ = 0;
  Dbc dbc_;
  DbcMessage* current_ = nullptr;
  bool skip_signals_ = false;
};

}  // namespace

const DbcSignal* DbcMessage::signal(std::string_view signal_name) const noexcept {
  for (const DbcSignal& s : signals) {
    if (s.name == signal_name) return &s;
  }
  return nullptr;
}

const DbcMessage* Dbc::message(std::uint32_t id, bool extended) const noexcept {
  for (const DbcMessage& m : messages) {
    if (m.id == id && m.extended == extended) return &m;
  }
  return nullptr;
}

const DbcMessage* Dbc::message(std::string_view name) const noexcept {
  for (const DbcMessage& m : messages) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

DbcParseResult parseDbc(std::string_view text) { return Parser(text).run(); }

}  // namespace hybridarm::device::can
