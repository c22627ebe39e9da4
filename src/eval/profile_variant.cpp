#include "mortonplan/eval/profile_variant.hpp"

#include "mortonplan/core/error.hpp"
#include "mortonplan/core/text.hpp"
#include "mortonplan/planner/planner.hpp"

namespace mortonplan {
namespace {

/// The last value given for `name`, "" when none.
std::string param_value(const ParamOverrides& params, std::string_view name) {
  std::string v;
  for (const auto& [k, val] : params)
    if (k == name) v = val;
  return v;
}

std::string trimmed(std::string_view s) { return std::string(trim(s, kBlank)); }

}  // namespace

ProfileVariant parse_variant(std::string_view spec) {
  const std::string whole(spec);
  ProfileVariant v;
  std::string_view rest = spec;
  const std::size_t eq = rest.find('=');
  const std::size_t colon = rest.find(':');
  if (eq != std::string_view::npos && (colon == std::string_view::npos || eq < colon)) {
    v.label = trimmed(rest.substr(0, eq));
    rest = rest.substr(eq + 1);
    if (v.label.empty()) throw InputError("--variant: empty label in '" + whole + "'");
  } else {
    v.label = trimmed(spec);
  }
  const std::size_t c = rest.find(':');
  v.planner = trimmed(rest.substr(0, c));
  if (v.planner.empty()) throw InputError("--variant: empty planner name in '" + whole + "'");
  find_planner(v.planner, "--variant");
  if (c != std::string_view::npos) {
    for (const std::string_view kv : split(rest.substr(c + 1), ',')) {
      const std::size_t e = kv.find('=');
      if (e == std::string_view::npos || trimmed(kv.substr(0, e)).empty())
        throw InputError("--variant: expected KEY=VALUE, got '" + std::string(kv) + "' in '" + whole + "'");
      v.params.emplace_back(trimmed(kv.substr(0, e)), trimmed(kv.substr(e + 1)));
    }
  }
  return v;
}

std::vector<ProfileVariant> default_variants() {
  return {parse_variant("rrt"), parse_variant("sw-linear=rrt-morton:store=linear"),
          parse_variant("sw-hashed=rrt-morton:store=hashed"), parse_variant("hw-cam=rrt-morton:store=cam")};
}

ParamOverrides run_params(const ProfileVariant& v, const ParamOverrides& common) {
  const ParamSet defaults = default_params(find_planner(v.planner));
  ParamOverrides out;
  for (const auto& [k, val] : common)
    if (defaults.has(k) && param_value(v.params, k).empty()) out.emplace_back(k, val);  // the variant's own win
  for (const auto& kv : v.params) out.push_back(kv);
  return out;
}

}  // namespace mortonplan
