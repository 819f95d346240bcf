// A --set override of a scene field, apart from the words that name it in messages.
#pragma once

#include <string>
#include <utility>

namespace tubeswarm {

// One override of a scene field: the assignment "path.to.field=value" and, apart from it, how messages name
// it (the flag that set it, such as "--duration 0"; empty: "--set ASSIGNMENT"). Apart, so that no byte of a
// value, a tab or a newline among them, is ever read as a label or as another override.
struct Override {
  Override(std::string assignment, std::string named_as = {})
      : assignment(std::move(assignment)), named_as(std::move(named_as)) {}
  Override(const char* assignment) : Override(std::string(assignment)) {}
  std::string assignment;
  std::string named_as;
};

}  // namespace tubeswarm
