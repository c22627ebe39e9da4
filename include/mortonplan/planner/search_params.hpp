#pragma once
// The parameters that the sampling planners share with one meaning, declared once for the built-in
// planners and the OMPL peers: the steering step, the goal bias and the time weight of the
// (x, y, w*t) metric (SearchParams), and the anytime budget (AnytimeParams). A planner's parameter
// struct derives from the ones it has and adds their rows to its table with the functions below,
// so that the names, ranges, defaults and help texts are written in one place.

#include <concepts>

#include "mortonplan/core/params.hpp"

namespace mortonplan {

/// The search's steering and sampling.
struct SearchParams {
  double step = 1.0;         ///< steering step: the longest tree edge in the (x, y, w*t) metric [map units]
  double goal_bias = 0.05;   ///< probability of sampling the goal region instead of the whole space
  double time_weight = 1.0;  ///< w in the metric sqrt(dx^2 + dy^2 + (w dt)^2) [map units per time step]
};

/// `table` with the rows step, goal-bias and time-weight, bound to T's SearchParams.
template <class T>
requires std::derived_from<T, SearchParams> ParamTable<T> with_search_params(ParamTable<T> table) {
  table.real("step", &T::step, 1e-6, 1e9, "steering step: the longest tree edge in the (x, y, w*t) metric [map units]")
      .real("goal-bias", &T::goal_bias, 0.0, 1.0, "probability of sampling the goal region instead of the whole space")
      .real("time-weight", &T::time_weight, 1e-6, 1e6,
            "w: weight of time in the metric sqrt(dx^2 + dy^2 + (w*dt)^2) [map units per time step]");
  return table;
}

/// The time weight of a planner's parameter set [map units per time step]: its `time-weight` (every
/// planner here has one), else SearchParams' default, for what measures a path in the (x, y, w*t)
/// metric outside the planner (refinement, length_xyt).
inline double time_weight_of(const ParamSet& params) {
  return params.has("time-weight") ? params.real("time-weight") : SearchParams{}.time_weight;
}

/// An anytime planner's budget.
struct AnytimeParams {
  double anytime_ms = 0.0;  ///< keep improving the path until this long after the start [ms]; 0 = first solution
};

/// `table` with the row anytime, bound to T's AnytimeParams.
template <class T>
requires std::derived_from<T, AnytimeParams> ParamTable<T> with_anytime_param(ParamTable<T> table) {
  table.real("anytime", &T::anytime_ms, 0.0, 86400e3,
             "keep improving the path until this long after the start [ms]; 0 = return the first solution "
             "(time-limit still caps it)");
  return table;
}

}  // namespace mortonplan
