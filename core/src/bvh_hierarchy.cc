// The HIERARCHY section of a BVH file (bvh_sections.h): joint blocks, their OFFSETs and CHANNELS.
#include <algorithm>
#include <string>
#include <utility>

#include "bvh_sections.h"
#include "bvh_tokens.h"

namespace mocap::bvh {
namespace {

// What a joint block has seen so far, for the checks at its closing brace.
struct OpenBlock {
  int joint = 0;
  int line = 0;  // of the ROOT/JOINT/End Site keyword
  bool has_offset = false;
  bool has_channels = false;
  bool has_end_site = false;
};

std::string joint_label(const BvhClip& clip, int j) {
  return clip.joints[j].end_site ? "End Site of " + quote(clip.joints[clip.joints[j].parent].name)
                                 : "joint " + quote(clip.joints[j].name);
}

// Reads the hierarchy a keyword at a time, each with the checks that keyword needs.
class HierarchyParser {
 public:
  HierarchyParser(const std::vector<std::string_view>& lines, BvhClip& clip)
      : tokens_(lines), clip_(clip) {}

  Result<std::size_t> run();

 private:
  Status open_joint(std::string_view word, int line);  // ROOT, JOINT or End (Site)
  Status close_block(int line);
  Status read_offset(int line);
  Status read_channels(int line);
  Result<std::size_t> end_at_motion(int line);
  Error end_of_input() const;
  std::string innermost() const { return joint_label(clip_, open_.back().joint); }

  Tokens tokens_;
  BvhClip& clip_;
  std::vector<OpenBlock> open_;
};

Result<std::size_t> HierarchyParser::run() {
  const auto first = tokens_.next();
  if (!first) return Error{"empty input: expected HIERARCHY"};
  if (!iequals(first->text, "HIERARCHY")) {
    return error_at(first->line, "missing HIERARCHY: the file starts with " + quote(first->text));
  }
  while (true) {
    const auto tok = tokens_.next();
    if (!tok) return end_of_input();
    const std::string_view word = tok->text;
    const int line = tok->line;
    Status step = Ok{};
    if (iequals(word, "ROOT") || iequals(word, "JOINT") || iequals(word, "End")) {
      step = open_joint(word, line);
    } else if (word == "{") {
      return error_at(line, "unbalanced braces: '{' without a ROOT, JOINT or End Site before it");
    } else if (word == "}") {
      step = close_block(line);
    } else if (iequals(word, "OFFSET")) {
      step = read_offset(line);
    } else if (iequals(word, "CHANNELS")) {
      step = read_channels(line);
    } else if (iequals(word, "MOTION")) {
      return end_at_motion(line);
    } else if (iequals(word, "HIERARCHY")) {
      return error_at(line, "a second HIERARCHY");
    } else {
      return error_at(line, "unexpected " + quote(word) +
                                (open_.empty() ? std::string(" (expected ROOT or MOTION)")
                                               : " in " + innermost()));
    }
    if (!step) return Error{step.error()};
  }
}

Error HierarchyParser::end_of_input() const {
  if (!open_.empty()) {
    return Error{"unbalanced braces: the file ends with " + std::to_string(open_.size()) +
                 " block(s) still open, innermost " + innermost() + " from line " +
                 std::to_string(open_.back().line)};
  }
  if (clip_.joints.empty()) return Error{"empty hierarchy: no ROOT after HIERARCHY"};
  return Error{"missing MOTION: the hierarchy ends at line " +
               std::to_string(tokens_.line_number()) + " with no MOTION section"};
}

Status HierarchyParser::open_joint(std::string_view word, int line) {
  const bool is_root = iequals(word, "ROOT");
  const bool is_joint = iequals(word, "JOINT");
  const bool is_end = iequals(word, "End");
  if (is_root && !open_.empty()) {
    return error_at(line, "ROOT inside " + innermost() + " (unbalanced braces?)");
  }
  if (!is_root && open_.empty()) {
    return error_at(line, std::string(is_joint ? "JOINT" : "End Site") +
                              " outside any ROOT block (unbalanced braces?)");
  }
  if (!is_root && clip_.joints[open_.back().joint].end_site) {
    return error_at(line, "an End Site cannot have children");
  }
  if (clip_.joints.size() >= static_cast<std::size_t>(kMaxBvhJoints)) {
    return error_at(line, "more than " + std::to_string(kMaxBvhJoints) + " joints");
  }

  BvhJoint joint;
  joint.parent = open_.empty() ? -1 : open_.back().joint;
  if (is_end) {
    const auto site = tokens_.next();
    if (!site || site->line != line || !iequals(site->text, "Site")) {
      return error_at(line, "expected 'End Site'");
    }
    OpenBlock& parent = open_.back();
    if (parent.has_end_site) {
      return error_at(line, joint_label(clip_, parent.joint) + " has a second End Site");
    }
    parent.has_end_site = true;
    joint.end_site = true;
    joint.name = clip_.joints[parent.joint].name + ":end";
  } else {
    const std::string_view name = tokens_.name();
    if (name.empty()) return error_at(line, std::string(word) + " has no name");
    if (name.size() > static_cast<std::size_t>(kMaxBvhNameLength)) {
      return error_at(line,
                      "joint name longer than " + std::to_string(kMaxBvhNameLength) + " bytes");
    }
    joint.name = std::string(name);
  }
  joint.first_channel = clip_.channel_count;
  clip_.joints.push_back(std::move(joint));
  const int index = static_cast<int>(clip_.joints.size()) - 1;

  const auto brace = tokens_.next();
  if (!brace || brace->text != "{") {
    return error_at(brace ? brace->line : line,
                    "expected '{' after " + joint_label(clip_, index) + ", found " +
                        (brace ? quote(brace->text) : std::string("the end of the file")));
  }
  open_.push_back(OpenBlock{index, line});
  return Ok{};
}

Status HierarchyParser::close_block(int line) {
  if (open_.empty()) return error_at(line, "unbalanced braces: '}' with no open block");
  const OpenBlock& block = open_.back();
  if (!block.has_offset) {
    return error_at(line, joint_label(clip_, block.joint) + " (line " + std::to_string(block.line) +
                              ") has no OFFSET");
  }
  open_.pop_back();
  return Ok{};
}

Status HierarchyParser::read_offset(int line) {
  if (open_.empty()) return error_at(line, "OFFSET outside any joint block");
  OpenBlock& block = open_.back();
  if (block.has_offset) {
    return error_at(line, joint_label(clip_, block.joint) + " has a second OFFSET");
  }
  const auto numbers = tokens_.rest_of_line();
  if (numbers.size() != 3) {
    return error_at(line, "OFFSET needs 3 numbers, found " + std::to_string(numbers.size()));
  }
  Eigen::Vector3d offset;
  for (int k = 0; k < 3; ++k) {
    double v = 0.0;
    const NumberStatus status = parse_double(numbers[static_cast<std::size_t>(k)], v);
    if (status != NumberStatus::ok) {
      return error_at(line, "OFFSET value " + quote(numbers[static_cast<std::size_t>(k)]) + " is " +
                                describe(status));
    }
    offset[k] = v;
  }
  clip_.joints[block.joint].offset = offset;
  block.has_offset = true;
  return Ok{};
}

Status HierarchyParser::read_channels(int line) {
  if (open_.empty()) return error_at(line, "CHANNELS outside any joint block");
  OpenBlock& block = open_.back();
  BvhJoint& joint = clip_.joints[block.joint];
  if (joint.end_site) return error_at(line, "an End Site cannot have CHANNELS");
  if (block.has_channels) {
    return error_at(line, joint_label(clip_, block.joint) + " has a second CHANNELS");
  }
  const auto words = tokens_.rest_of_line();
  const std::optional<int> count = words.empty() ? std::nullopt : parse_int(words.front());
  if (!count || *count < 0 || *count > 6) {
    return error_at(line, "bad CHANNELS count " +
                              (words.empty() ? std::string("(none)") : quote(words.front())) +
                              ": expected 0 to 6");
  }
  if (words.size() - 1 != static_cast<std::size_t>(*count)) {
    return error_at(line, "bad CHANNELS count: CHANNELS " + std::to_string(*count) + " lists " +
                              std::to_string(words.size() - 1) + " channel(s)");
  }
  for (std::size_t k = 1; k < words.size(); ++k) {
    const auto channel = channel_from_name(words[k]);
    if (!channel) {
      return error_at(line, "unknown channel name " + quote(words[k]) +
                                " (expected Xposition, Yposition, Zposition, Xrotation, "
                                "Yrotation or Zrotation)");
    }
    if (std::find(joint.channels.begin(), joint.channels.end(), *channel) != joint.channels.end()) {
      return error_at(line, "channel " + quote(words[k]) + " listed twice");
    }
    joint.channels.push_back(*channel);
  }
  joint.first_channel = clip_.channel_count;
  clip_.channel_count += *count;
  block.has_channels = true;
  return Ok{};
}

Result<std::size_t> HierarchyParser::end_at_motion(int line) {
  if (!open_.empty()) {
    return error_at(line, "unbalanced braces: MOTION with " + std::to_string(open_.size()) +
                              " block(s) still open, innermost " + innermost() + " from line " +
                              std::to_string(open_.back().line));
  }
  if (clip_.joints.empty()) return error_at(line, "empty hierarchy: no ROOT before MOTION");
  if (!tokens_.at_line_end()) return error_at(line, "unexpected text after MOTION");
  if (clip_.channel_count == 0) return error_at(line, "the hierarchy declares no channels");
  return tokens_.next_line_index();
}

}  // namespace

Result<std::size_t> parse_hierarchy(const std::vector<std::string_view>& lines, BvhClip& clip) {
  return HierarchyParser(lines, clip).run();
}

}  // namespace mocap::bvh
