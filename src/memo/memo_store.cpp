#include "mortonplan/memo/memo_store.hpp"

#include <string>

#include "mortonplan/core/error.hpp"

namespace mortonplan {

std::string_view to_string(Replacement r) { return choice_name(kReplacementChoices, r); }

}  // namespace mortonplan
