#include "mortonplan/memo/memo_store.hpp"

#include <string>

#include "mortonplan/core/error.hpp"

namespace mortonplan {

Replacement parse_replacement(std::string_view text, std::string_view flag) {
  if (text == "lru") return Replacement::Lru;
  if (text == "fifo") return Replacement::Fifo;
  if (text == "random") return Replacement::Random;
  throw InputError(std::string(flag) + ": unknown replacement policy '" + std::string(text) +
                   "' (expected lru, fifo or random)");
}

std::string_view to_string(Replacement r) {
  switch (r) {
    case Replacement::Lru:
      return "lru";
    case Replacement::Fifo:
      return "fifo";
    case Replacement::Random:
      return "random";
  }
  return "unknown";
}

}  // namespace mortonplan
