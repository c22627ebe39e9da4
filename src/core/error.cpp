#include "mortonplan/core/error.hpp"

#include "mortonplan/core/text.hpp"

namespace mortonplan {

InputError::InputError(const std::string& what) : std::runtime_error(one_line(what)) {}

}  // namespace mortonplan
