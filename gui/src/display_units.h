#pragma once

// How the desktop application shows lengths and filter widths, a preference (View ▸ Units)
// remembered across sessions. A take keeps its own length unit (CMU's ASF unit is 5.644 cm) and
// the scene its σ strings; only what is shown and typed is converted, here.

namespace trajex::gui {

enum class LengthDisplay { Metres, Centimetres };
enum class SigmaDisplay { Seconds, Frames };

struct DisplayUnits {
  LengthDisplay length = LengthDisplay::Centimetres;
  SigmaDisplay sigma = SigmaDisplay::Seconds;

  // One take unit (of `metresPerUnit` metres) as shown.
  double lengthScale(double metresPerUnit) const {
    return metresPerUnit * (length == LengthDisplay::Metres ? 1.0 : 100.0);
  }
  const char* lengthName() const { return length == LengthDisplay::Metres ? "m" : "cm"; }
  const char* sigmaName() const { return sigma == SigmaDisplay::Seconds ? "s" : "frames"; }
  // σ as shown, from seconds and back, for a take of `frameTime` seconds per frame.
  double sigmaShown(double seconds, double frameTime) const {
    return sigma == SigmaDisplay::Seconds ? seconds : seconds / frameTime;
  }
  double sigmaSeconds(double shown, double frameTime) const {
    return sigma == SigmaDisplay::Seconds ? shown : shown * frameTime;
  }
  bool operator==(const DisplayUnits&) const = default;
};

}  // namespace trajex::gui
