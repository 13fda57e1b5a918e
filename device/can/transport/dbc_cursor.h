#pragma once
// Internal to the DBC parser (dbc.cpp): a cursor over one statement's text. Not part of the API.

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace hybridarm::device::can::dbc_detail {

inline bool isIdentStart(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
}
inline bool isIdentChar(char c) { return isIdentStart(c) || (c >= '0' && c <= '9'); }
inline bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// A cursor over one statement's text; every reader skips leading blanks first.
class Cursor {
 public:
  explicit Cursor(std::string_view s) : s_(s) {}

  void skipBlanks() {
    while (pos_ < s_.size() && isBlank(s_[pos_])) ++pos_;
  }
  bool atEnd() {
    skipBlanks();
    return pos_ >= s_.size();
  }
  char peek() {
    skipBlanks();
    return pos_ < s_.size() ? s_[pos_] : '\0';
  }
  bool consume(char c) {
    if (peek() != c) return false;
    ++pos_;
    return true;
  }
  // The next character with no blank skipped (the sign after "@1").
  bool consumeImmediate(char c) {
    if (pos_ >= s_.size() || s_[pos_] != c) return false;
    ++pos_;
    return true;
  }
  std::optional<std::string_view> identifier() {
    skipBlanks();
    if (pos_ >= s_.size() || !isIdentStart(s_[pos_])) return std::nullopt;
    const std::size_t b = pos_;
    while (pos_ < s_.size() && isIdentChar(s_[pos_])) ++pos_;
    return s_.substr(b, pos_ - b);
  }
  std::optional<std::uint64_t> unsignedInt() {
    skipBlanks();
    std::uint64_t v = 0;
    auto [p, ec] = std::from_chars(s_.data() + pos_, s_.data() + s_.size(), v);
    if (ec != std::errc()) return std::nullopt;
    pos_ = static_cast<std::size_t>(p - s_.data());
    return v;
  }
  std::optional<std::int64_t> signedInt() {
    skipBlanks();
    std::int64_t v = 0;
    auto [p, ec] = std::from_chars(s_.data() + pos_, s_.data() + s_.size(), v);
    if (ec != std::errc()) return std::nullopt;
    pos_ = static_cast<std::size_t>(p - s_.data());
    return v;
  }
  std::optional<double> number() {
    skipBlanks();
    std::size_t b = pos_;
    if (b < s_.size() && s_[b] == '+') ++b;  // from_chars takes no '+'
    double v = 0.0;
    auto [p, ec] = std::from_chars(s_.data() + b, s_.data() + s_.size(), v);
    if (ec != std::errc() || !std::isfinite(v)) return std::nullopt;
    pos_ = static_cast<std::size_t>(p - s_.data());
    return v;
  }
  std::optional<std::string> quoted() {
    if (!consume('"')) return std::nullopt;
    std::string out;
    while (pos_ < s_.size() && s_[pos_] != '"') {
      if (s_[pos_] == '\\' && pos_ + 1 < s_.size()) ++pos_;
      out += s_[pos_++];
    }
    if (pos_ >= s_.size()) return std::nullopt;
    ++pos_;
    return out;
  }
  std::string_view rest() {
    skipBlanks();
    return s_.substr(pos_);
  }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
};

}  // namespace hybridarm::device::can::dbc_detail
