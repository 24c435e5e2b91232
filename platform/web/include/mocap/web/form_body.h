// A field of an application/x-www-form-urlencoded body (a login form's `password=...`). Pure.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace mocap::web {

// The decoded value of the first field `name` ('+' is a space, %HH a byte); nullopt when it is
// absent or badly encoded.
std::optional<std::string> form_field(std::string_view body, std::string_view name);

}  // namespace mocap::web
