// The BVH parser's text layer (bvh_tokens.h).
#include "bvh_tokens.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>
#include <utility>

namespace mocap::bvh {
namespace {

constexpr std::size_t kQuoteLength = 40;  // longest token quoted back in an error message

bool is_brace(char c) { return c == '{' || c == '}'; }

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

std::string at_line(int line) { return "line " + std::to_string(line) + ": "; }

constexpr std::array<std::pair<std::string_view, BvhChannel>, 6> kChannelNames{{
    {"Xposition", BvhChannel::Xposition},
    {"Yposition", BvhChannel::Yposition},
    {"Zposition", BvhChannel::Zposition},
    {"Xrotation", BvhChannel::Xrotation},
    {"Yrotation", BvhChannel::Yrotation},
    {"Zrotation", BvhChannel::Zrotation},
}};

}  // namespace

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

bool istarts_with(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && iequals(s.substr(0, prefix.size()), prefix);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::string quote(std::string_view s) {
  std::string out = "'";
  const std::size_t n = std::min(s.size(), kQuoteLength);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    out += (c >= 0x20 && c < 0x7f) ? s[i] : '?';
  }
  if (s.size() > n) out += "...";
  out += "'";
  return out;
}

Error error_at(int line, const std::string& what) { return Error{at_line(line) + what}; }

std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n' || text[i] == '\r') {
      lines.push_back(text.substr(start, i - start));
      if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      start = i + 1;
    }
  }
  if (start < text.size()) lines.push_back(text.substr(start));
  return lines;
}

NumberStatus parse_double(std::string_view s, double& out) {
  // from_chars rejects a leading '+', which some writers emit.
  if (s.size() > 1 && s.front() == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  if (s.empty()) return NumberStatus::not_number;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, out, std::chars_format::general);
  if (ptr != end) return NumberStatus::not_number;
  if (ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
  if (ec != std::errc()) return NumberStatus::not_number;
  if (!std::isfinite(out)) return NumberStatus::not_finite;
  return NumberStatus::ok;
}

std::optional<int> parse_int(std::string_view s) {
  if (s.size() > 1 && s.front() == '+') s.remove_prefix(1);
  int value = 0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, value);
  if (s.empty() || ptr != end || ec != std::errc()) return std::nullopt;
  return value;
}

int line_number(std::size_t index) {
  return static_cast<int>(
      std::min<std::size_t>(index + 1, static_cast<std::size_t>(std::numeric_limits<int>::max())));
}

std::string describe(NumberStatus status) {
  switch (status) {
    case NumberStatus::ok: return "ok";
    case NumberStatus::not_number: return "not a number";
    case NumberStatus::out_of_range: return "out of range";
    case NumberStatus::not_finite: return "not finite";
  }
  return "invalid";
}

std::optional<BvhChannel> channel_from_name(std::string_view s) {
  for (const auto& [name, channel] : kChannelNames) {
    if (iequals(s, name)) return channel;
  }
  return std::nullopt;
}

std::optional<Token> Tokens::next() {
  if (!skip_to_token()) return std::nullopt;
  const std::string_view l = lines_[li_];
  std::size_t end = pi_ + 1;
  if (!is_brace(l[pi_])) {
    while (end < l.size() && !is_space(l[end]) && !is_brace(l[end])) ++end;
  }
  Token t{l.substr(pi_, end - pi_), line_number()};
  pi_ = end;
  return t;
}

std::vector<std::string_view> Tokens::rest_of_line() {
  std::vector<std::string_view> out;
  while (!at_line_end()) {
    if (is_brace(lines_[li_][pi_])) break;
    out.push_back(next()->text);
  }
  return out;
}

std::string_view Tokens::name() {
  if (li_ >= lines_.size()) return {};
  const std::string_view l = lines_[li_];
  std::size_t end = pi_;
  while (end < l.size() && !is_brace(l[end])) ++end;
  const std::string_view n = trim(l.substr(pi_, end - pi_));
  pi_ = end;
  return n;
}

bool Tokens::at_line_end() {
  if (li_ >= lines_.size()) return true;
  const std::string_view l = lines_[li_];
  while (pi_ < l.size() && is_space(l[pi_])) ++pi_;
  return pi_ >= l.size();
}

bool Tokens::skip_to_token() {
  while (li_ < lines_.size()) {
    const std::string_view l = lines_[li_];
    while (pi_ < l.size() && is_space(l[pi_])) ++pi_;
    if (pi_ < l.size()) return true;
    ++li_;
    pi_ = 0;
  }
  return false;
}

}  // namespace mocap::bvh

namespace mocap {

std::string_view channel_name(BvhChannel c) {
  for (const auto& [name, channel] : bvh::kChannelNames) {
    if (channel == c) return name;
  }
  return "?";
}

}  // namespace mocap
