// A scene that cannot be loaded: where (file:line:col, or the --set that gave the value), which field,
// and what was expected. The command line prints it and exits with status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace tubeswarm {

class SceneError : public std::runtime_error {
 public:
  SceneError(std::string location, std::string field, std::string message)
      : std::runtime_error(location + ": " + (field.empty() ? "" : field + ": ") + message),
        location_(std::move(location)), field_(std::move(field)) {}
  const std::string& location() const { return location_; }
  const std::string& field() const { return field_; }

 private:
  std::string location_;
  std::string field_;
};

}  // namespace tubeswarm
