#include "mortonplan/memo/memo_store.hpp"

#include <string>

#include "mortonplan/core/error.hpp"

namespace mortonplan {

Replacement parse_replacement(std::string_view text, std::string_view flag) {
  for (const Choice<Replacement>& c : kReplacementChoices)
    if (c.name == text) return c.value;
  throw InputError(std::string(flag) + ": unknown replacement policy '" + std::string(text) + "' (expected " +
                   choice_list(kReplacementChoices, ", ") + ")");
}

std::string_view to_string(Replacement r) { return choice_name(kReplacementChoices, r); }

}  // namespace mortonplan
