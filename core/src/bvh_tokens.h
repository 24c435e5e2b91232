// The BVH parser's text layer (parse_bvh, bvh.h): lines, a bounded line-aware tokenizer, numbers,
// channel names, and error messages that name the line and quote the input safely. Never
// throws. Internal.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocap/core/bvh.h"
#include "mocap/core/result.h"

namespace mocap::bvh {

bool is_space(char c);
bool iequals(std::string_view a, std::string_view b);  // ASCII, case-insensitive
bool istarts_with(std::string_view s, std::string_view prefix);
std::string_view trim(std::string_view s);

// A token as it may be quoted in a message: bounded, and with unprintable bytes replaced, so
// that a fuzzed file cannot put control characters or megabytes into a log line.
std::string quote(std::string_view s);
// "line <n>: <what>".
Error error_at(int line, const std::string& what);
// The 1-based number of line `index`, capped at INT_MAX.
int line_number(std::size_t index);

// Splits into lines at LF, CRLF or a lone CR. The views point into `text`.
std::vector<std::string_view> split_lines(std::string_view text);

enum class NumberStatus { ok, not_number, out_of_range, not_finite };
// A finite double, with an optional leading '+'.
NumberStatus parse_double(std::string_view s, double& out);
std::optional<int> parse_int(std::string_view s);
std::string describe(NumberStatus status);  // "not a number", ...

std::optional<BvhChannel> channel_from_name(std::string_view s);  // case-insensitive

struct Token {
  std::string_view text;
  int line = 0;  // 1-based
};

// Whitespace-separated tokens over pre-split lines; '{' and '}' are tokens of their own even when
// written against a word.
class Tokens {
 public:
  explicit Tokens(const std::vector<std::string_view>& lines) : lines_(lines) {}

  std::optional<Token> next();
  // The tokens left on the current line up to a brace (so "End Site { OFFSET 0 1 0 }" works),
  // consumed.
  std::vector<std::string_view> rest_of_line();
  // The rest of the current line up to a brace, trimmed, consumed: a joint name, which may
  // contain spaces.
  std::string_view name();
  // Skips spaces on the current line; true if nothing is left on it.
  bool at_line_end();

  // Index of the line after the current one (where the motion section starts after MOTION).
  [[nodiscard]] std::size_t next_line_index() const { return li_ + 1; }
  [[nodiscard]] int line_number() const { return bvh::line_number(li_); }

 private:
  bool skip_to_token();

  const std::vector<std::string_view>& lines_;
  std::size_t li_ = 0;
  std::size_t pi_ = 0;
};

}  // namespace mocap::bvh
