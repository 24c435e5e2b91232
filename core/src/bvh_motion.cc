// The MOTION section of a BVH file (bvh_sections.h): the frame count, the frame time and one line
// of channel values per frame.
#include <algorithm>
#include <initializer_list>
#include <optional>
#include <string>

#include "bvh_sections.h"
#include "bvh_tokens.h"

namespace mocap::bvh {
namespace {

// Index of the next non-blank line at or after `i`, or lines.size().
std::size_t skip_blank(const std::vector<std::string_view>& lines, std::size_t i) {
  while (i < lines.size() && trim(lines[i]).empty()) ++i;
  return i;
}

// Matches "<keyword>:" at the start of `line` (keyword words separated by any whitespace,
// case-insensitive) and returns the trimmed remainder.
std::optional<std::string_view> after_label(std::string_view line,
                                            std::initializer_list<std::string_view> words) {
  std::string_view s = trim(line);
  bool first = true;
  for (const std::string_view w : words) {
    if (!first) {
      const std::size_t before = s.size();
      s = trim(s);
      if (s.size() == before) return std::nullopt;  // words must be separated
    }
    first = false;
    if (!istarts_with(s, w)) return std::nullopt;
    s.remove_prefix(w.size());
  }
  s = trim(s);
  if (s.empty() || s.front() != ':') return std::nullopt;
  s.remove_prefix(1);
  return trim(s);
}

// Reads "Frames:" and "Frame Time:" (from line `i` on, blank lines skipped) into the clip.
// Returns the index of the Frame Time line.
Result<std::size_t> read_header(const std::vector<std::string_view>& lines, std::size_t i,
                                BvhClip& clip) {
  i = skip_blank(lines, i);
  if (i >= lines.size()) return Error{"missing 'Frames:' line after MOTION"};
  const auto frames_text = after_label(lines[i], {"Frames"});
  if (!frames_text) {
    return error_at(line_number(i), "missing 'Frames:': expected 'Frames: <count>', found " +
                                        quote(trim(lines[i])));
  }
  const auto frames = parse_int(*frames_text);
  if (!frames || *frames < 0) {
    return error_at(line_number(i), "bad frame count " + quote(*frames_text));
  }
  if (*frames == 0) return error_at(line_number(i), "Frames: 0, a clip needs at least one frame");

  i = skip_blank(lines, i + 1);
  if (i >= lines.size()) return Error{"missing 'Frame Time:' line after 'Frames:'"};
  const auto time_text = after_label(lines[i], {"Frame", "Time"});
  if (!time_text) {
    return error_at(
        line_number(i),
        "missing 'Frame Time:': expected 'Frame Time: <seconds>', found " + quote(trim(lines[i])));
  }
  double frame_time = 0.0;
  const NumberStatus time_status = parse_double(*time_text, frame_time);
  if (time_status != NumberStatus::ok) {
    return error_at(line_number(i),
                    "Frame Time " + quote(*time_text) + " is " + describe(time_status));
  }
  if (frame_time <= 0.0) {
    return error_at(line_number(i), "Frame Time must be > 0, found " + quote(*time_text));
  }
  clip.frames = *frames;
  clip.frame_time = frame_time;
  return i;
}

// Which joint each column of a motion line belongs to, for error messages.
std::vector<int> column_joints(const BvhClip& clip) {
  std::vector<int> column_joint(static_cast<std::size_t>(clip.channel_count));
  for (std::size_t j = 0; j < clip.joints.size(); ++j) {
    for (std::size_t k = 0; k < clip.joints[j].channels.size(); ++k) {
      column_joint[static_cast<std::size_t>(clip.joints[j].first_channel) + k] =
          static_cast<int>(j);
    }
  }
  return column_joint;
}

// Appends the values of motion line `i` (frame `frame`, 0-based) to clip.values, at most
// channel_count of them. Returns how many the line holds (0: blank).
Result<std::size_t> read_values(const std::vector<std::string_view>& lines, std::size_t i,
                                int frame, const std::vector<int>& column_joint, BvhClip& clip) {
  const auto columns = static_cast<std::size_t>(clip.channel_count);
  const std::string_view l = lines[i];
  std::size_t p = 0;
  std::size_t column = 0;
  while (true) {
    while (p < l.size() && is_space(l[p])) ++p;
    if (p >= l.size()) break;
    std::size_t end = p;
    while (end < l.size() && !is_space(l[end])) ++end;
    if (column < columns) {
      const std::string_view word = l.substr(p, end - p);
      double v = 0.0;
      const NumberStatus status = parse_double(word, v);
      if (status != NumberStatus::ok) {
        const BvhJoint& joint = clip.joints[static_cast<std::size_t>(column_joint[column])];
        const std::size_t k = column - static_cast<std::size_t>(joint.first_channel);
        return error_at(line_number(i), "frame " + std::to_string(frame + 1) + ", value " +
                                            std::to_string(column + 1) + " (" + quote(joint.name) +
                                            " " + std::string(channel_name(joint.channels[k])) +
                                            ") " + quote(word) + " is " + describe(status));
      }
      clip.values.push_back(v);
    }
    ++column;
    p = end;
  }
  return column;
}

}  // namespace

Status parse_motion(const std::vector<std::string_view>& lines, std::size_t i, BvhClip& clip) {
  const auto header = read_header(lines, i, clip);
  if (!header) return Error{header.error()};
  i = *header;
  const std::vector<int> column_joint = column_joints(clip);

  // Never reserve from the declared count alone: it is untrusted. Every frame needs a line.
  const std::size_t remaining = lines.size() - (i + 1);
  const std::size_t expected = std::min(static_cast<std::size_t>(clip.frames), remaining);
  clip.values.reserve(expected * static_cast<std::size_t>(clip.channel_count));

  const auto columns = static_cast<std::size_t>(clip.channel_count);
  int frame = 0;
  for (++i; i < lines.size() && frame < clip.frames; ++i) {
    const auto values = read_values(lines, i, frame, column_joint, clip);
    if (!values) return Error{values.error()};
    if (*values == 0) continue;  // a blank line
    if (*values != columns) {
      return error_at(line_number(i), "frame " + std::to_string(frame + 1) + " has " +
                                          std::to_string(*values) + " values, expected " +
                                          std::to_string(columns));
    }
    ++frame;
  }
  if (frame < clip.frames) {
    return Error{"Frames: " + std::to_string(clip.frames) + " declared but only " +
                 std::to_string(frame) + " motion line(s) found"};
  }
  return Ok{};
}

}  // namespace mocap::bvh
