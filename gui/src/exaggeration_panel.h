#pragma once

// The Exaggerate panel: the whole-take filter (cartoon or seed, σ, exaggeration as a multiple of
// σ², planted feet) and the end-point stretch (joints, frames, K × chord, the σ range the end
// points interpolate between), σ in the unit the user chose, and a line saying which of the
// two the scene does now. It edits the document and follows it: the take's frame range, the
// plots' σ, and the scene's exaggeration when that changes elsewhere (a loaded scene, undo).

#include <QWidget>
#include <optional>

#include "display_units.h"
#include "scene_edits.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace trajex::gui {

class Document;

class ExaggerationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ExaggerationPanel(Document& document, QWidget* parent = nullptr);

  // How end points are moved, as set here (for a stretch, and for handles dragged in 3D).
  edits::EndPointOptions endPointOptions() const;

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  void onBuilt();
  void showUnits();
  void showInEffect();
  // The in-effect label as tall as its wrapped text needs at its width.
  void fitInEffect();
  void showScene();
  double sigmaSeconds() const;
  // A scene's σ string ("0.1s", "12f") as the σ boxes show it; 0 for none.
  double shownSigma(const std::string& text) const;

  Document& document_;
  QComboBox* mode_;
  QDoubleSpinBox* sigma_;
  QDoubleSpinBox* strength_;  // A / σ²
  QCheckBox* keepFeet_;
  QCheckBox* surface_;
  QLineEdit* stretchJoints_;
  QSpinBox* stretchFirst_;
  QSpinBox* stretchLast_;
  QDoubleSpinBox* stretchFactor_;
  QDoubleSpinBox* sigma1_;  // the end-point fit's widths, in the σ unit shown
  QDoubleSpinBox* sigma2_;
  QLabel* inEffect_;
  DisplayUnits shownUnits_;
  double shownFrameTime_ = 1.0 / 120;
  std::optional<scene::ExaggerateSpec> shownScene_;  // the scene's, as the panel last showed it
  bool showing_ = false;                             // values set by the panel itself, not typed
};

}  // namespace trajex::gui
