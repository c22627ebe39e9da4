#pragma once
// Visitor helper for std::visit over several lambdas.

namespace mortonplan::detail {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace mortonplan::detail
