#include "trajex/vis/palette.h"

#include "trajex/core/character_color.h"

namespace trajex::vis {

Rgb characterColor(int index) {
  // One table for renders and glTF figures (core/character_color.h).
  return core::characterColor(index);
}

}  // namespace trajex::vis
