#pragma once

// The whole-take filters a user chooses by name, in one table: the command line's --mode, the
// scene files' "mode", the desktop application's filter box, batch and reports all read it.
// Adding a filter is one row here and its function in a file of its own.

#include <limits>
#include <span>
#include <string_view>

#include "trajex/core/choices.h"
#include "trajex/core/convolution.h"
#include "trajex/core/log_kernel.h"
#include "trajex/core/trajectories.h"

namespace trajex::core {

enum class FilterMode { Seed, Cartoon };

struct FilterParams {
  Sigma sigma{0.1, SigmaUnit::Seconds};
  // The cartoon amplitude A in s²; NaN means the mode's default (σ² for cartoon). Modes without
  // an amount refuse any other value.
  double amount = std::numeric_limits<double>::quiet_NaN();
  double fps = 120;
  Boundary boundary = Boundary::Reflect;
};

using FilterFunction = Trajectories (*)(const Trajectories& positions, const FilterParams& params);

struct FilterModeRow {
  FilterMode value;
  std::string_view name;
  std::string_view help;
  bool takesAmount;
  FilterFunction apply;
};

// s = j ⊗ −LoG_σ, translated to start where each joint starts (trajectory_filter.h).
Trajectories applySeedFilter(const Trajectories& positions, const FilterParams& params);
// x* = x − A·(x ⊗ G''_σ), A defaulting to σ² (a +74 % boost at the filter's peak frequency).
Trajectories applyCartoonFilter(const Trajectories& positions, const FilterParams& params);

inline constexpr FilterModeRow kFilterModes[] = {
    {FilterMode::Cartoon, "cartoon", "x - A*(x conv G''_sigma), Wang et al. 2006 (A in s^2)", true,
     applyCartoonFilter},
    {FilterMode::Seed, "seed",
     "j conv -LoG_sigma of the exaggeration paper, moved to start where the joint starts", false,
     applySeedFilter},
};

template <>
struct Choices<FilterMode> {
  static constexpr std::string_view what = "filter mode";
  static std::span<const FilterModeRow> rows() { return kFilterModes; }
};

// The filter `mode` over the whole take. A mode without an amount given one is an InputError.
Trajectories filterTrajectories(const Trajectories& positions, FilterMode mode,
                                const FilterParams& params);

}  // namespace trajex::core
