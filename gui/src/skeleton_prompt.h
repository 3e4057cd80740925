#pragma once

// An AMC take stores motion only; its skeleton is an ASF file, found beside it (the only .asf
// in its folder) or, when there is none or several, asked for with a file dialog that says
// why. The desktop application's way of the command line's --skeleton.

#include <QString>
#include <optional>
#include <string>

class QWidget;

namespace trajex::gui {

// The skeleton file to read `take` with: empty when the reader needs none given (a BVH, or an
// AMC with one ASF beside it), the chosen file otherwise; nullopt when the user cancelled.
std::optional<std::string> skeletonFor(const QString& take, QWidget* parent);

}  // namespace trajex::gui
