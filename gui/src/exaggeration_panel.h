#pragma once

// The Exaggerate panel: the whole-take filter (cartoon or seed, σ, amount, planted feet) and
// the end-point stretch (joints, frames, K × chord, the σ range the end points interpolate
// between). It edits the document and follows it (the take's frame range, the plots' σ).

#include <QWidget>

#include "scene_edits.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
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

 private:
  void onBuilt();

  Document& document_;
  QComboBox* mode_;
  QDoubleSpinBox* sigma_;
  QDoubleSpinBox* amount_;
  QCheckBox* keepFeet_;
  QLineEdit* stretchJoints_;
  QSpinBox* stretchFirst_;
  QSpinBox* stretchLast_;
  QDoubleSpinBox* stretchFactor_;
  QDoubleSpinBox* sigma1_;  // the end-point fit's widths, frames
  QDoubleSpinBox* sigma2_;
};

}  // namespace trajex::gui
