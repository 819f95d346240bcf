// The programs tubeswarm starts (ffmpeg for videos, python3 for plots), found on PATH.
#pragma once

#include <optional>
#include <string>

namespace tubeswarm {

// The full path of `program` on PATH, if it is there and executable.
std::optional<std::string> find_program(const std::string& program);

}  // namespace tubeswarm
