#pragma once
// ConfigError: a Morton store's configuration was rejected. Every store config check throws it (the
// set-associative store's MemoConfig, the CAM's CamConfig). It names the offending config field, so
// that a caller that maps its own parameters to the fields (the planner's flags) can name those.

#include <string>
#include <utility>

#include "mortonplan/core/error.hpp"

namespace mortonplan {

class ConfigError : public InputError {
 public:
  /// `field`: the config field's name as spelled in the struct (e.g. "capacity_bytes", "ways",
  /// "mask_bits"); `message`: one line, which names the store, the field and its value.
  ConfigError(std::string field, const std::string& message) : InputError(message), field_(std::move(field)) {}

  /// The rejected field's name.
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

}  // namespace mortonplan
