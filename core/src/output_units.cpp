#include "trajex/core/output_units.h"

namespace trajex::core {

LengthUnit outputLengthUnit(OutputUnits units, const LengthUnit& file) {
  const OutputUnitsRow& row = choiceRow(units);
  if (units == OutputUnits::File) return file;
  return {row.metresPerUnit, true, std::string(row.help)};
}

double lengthScale(OutputUnits units, const LengthUnit& file) {
  if (units == OutputUnits::File) return 1.0;
  return file.metresPerUnit / choiceRow(units).metresPerUnit;
}

}  // namespace trajex::core
