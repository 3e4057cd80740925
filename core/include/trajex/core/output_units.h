#pragma once

// The length unit trajex writes lengths in, chosen by name (`--units`, batch, the desktop
// application's export): the take's own unit, metres or centimetres. BVH has no field for its
// unit, so a reader (trajex's own too, see guessLengthUnit) infers it from the skeleton's size:
// a human in metres or centimetres reads back as what it was written in.

#include <span>
#include <string>
#include <string_view>

#include "trajex/core/choices.h"
#include "trajex/core/skeleton.h"

namespace trajex::core {

enum class OutputUnits { File, Metres, Centimetres };

struct OutputUnitsRow {
  OutputUnits value;
  std::string_view name;
  std::string_view help;
  double metresPerUnit;  // 0 for File: the take's own
};

inline constexpr OutputUnitsRow kOutputUnits[] = {
    {OutputUnits::File, "file", "the take's own unit, as read (no scaling)", 0.0},
    {OutputUnits::Metres, "m", "metres", 1.0},
    {OutputUnits::Centimetres, "cm", "centimetres", 0.01},
};

template <>
struct Choices<OutputUnits> {
  static constexpr std::string_view what = "length unit";
  static std::span<const OutputUnitsRow> rows() { return kOutputUnits; }
};

// What a length written in `units` measures, for a take whose own unit is `file`: metres per
// unit, known when the take's unit is known or the output's is chosen, and a description.
LengthUnit outputLengthUnit(OutputUnits units, const LengthUnit& file);

// The factor that turns the take's lengths into `units`: file.metresPerUnit over the output's
// metres per unit, exactly 1 for File.
double lengthScale(OutputUnits units, const LengthUnit& file);

}  // namespace trajex::core
