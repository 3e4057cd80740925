#include "exaggeration_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>

#include "choice_box.h"
#include "document.h"
#include "trajex/core/filter_modes.h"

namespace trajex::gui {

ExaggerationPanel::ExaggerationPanel(Document& document, QWidget* parent)
    : QWidget(parent), document_(document) {
  auto* form = new QFormLayout(this);
  mode_ = new QComboBox(this);
  addChoices<core::FilterMode>(mode_);
  form->addRow("Filter", mode_);
  sigma_ = new QDoubleSpinBox(this);
  sigma_->setRange(0.01, 2.0);
  sigma_->setSingleStep(0.01);
  sigma_->setDecimals(3);
  sigma_->setSuffix(" s");
  sigma_->setValue(document_.responseSigmaS());
  form->addRow("σ", sigma_);
  amount_ = new QDoubleSpinBox(this);
  amount_->setRange(0, 1);
  amount_->setDecimals(4);
  amount_->setSingleStep(0.002);
  amount_->setSpecialValueText("σ² (default)");
  amount_->setSuffix(" s²");
  form->addRow("Amount A", amount_);
  keepFeet_ = new QCheckBox("Keep planted feet", this);
  keepFeet_->setChecked(true);
  form->addRow(keepFeet_);
  auto* buttons = new QHBoxLayout();
  auto* apply = new QPushButton("Apply", this);
  auto* remove = new QPushButton("Remove", this);
  buttons->addWidget(apply);
  buttons->addWidget(remove);
  form->addRow(buttons);
  // End points instead of the whole-take filter (the exaggeration paper's stretch).
  stretchJoints_ = new QLineEdit(this);
  stretchJoints_->setPlaceholderText("joints, e.g. rwrist,lwrist (default: the selected joint)");
  form->addRow("End points of", stretchJoints_);
  auto* frames = new QHBoxLayout();
  stretchFirst_ = new QSpinBox(this);
  stretchLast_ = new QSpinBox(this);
  for (QSpinBox* b : {stretchFirst_, stretchLast_}) {
    b->setRange(0, 0);
    frames->addWidget(b);
  }
  form->addRow("Over frames", frames);
  stretchFactor_ = new QDoubleSpinBox(this);
  stretchFactor_->setRange(0.05, 20);
  stretchFactor_->setValue(2);
  stretchFactor_->setSingleStep(0.25);
  stretchFactor_->setSuffix(" × chord");
  form->addRow("Stretch", stretchFactor_);
  auto* widths = new QHBoxLayout();
  sigma1_ = new QDoubleSpinBox(this);
  sigma2_ = new QDoubleSpinBox(this);
  for (QDoubleSpinBox* b : {sigma1_, sigma2_}) {
    // The lowest value reads "auto": two widths chosen per joint to bracket its target.
    b->setRange(0, 20);
    b->setDecimals(2);
    b->setSingleStep(0.1);
    b->setSuffix(" frames");
    b->setSpecialValueText("auto");
    b->setValue(0);
    widths->addWidget(b);
  }
  sigma1_->setToolTip(
      "The end points of the inverted-LoG filter for widths in this range lie near one line; a "
      "target is reached by interpolating between the two. \"auto\" picks two that bracket "
      "each target, so the end point is never extrapolated.");
  form->addRow("σ range", widths);
  auto* stretch = new QPushButton("Stretch end points", this);
  form->addRow(stretch);
  auto* note = new QLabel(
      "The result is solved with IK so bones keep their lengths; the plots show the change "
      "before and after. After a stretch, Ctrl-drag a red handle in the 3D view to put that "
      "end point anywhere.",
      this);
  note->setWordWrap(true);
  form->addRow(note);

  connect(stretch, &QPushButton::clicked, this, [this] {
    QStringList joints = stretchJoints_->text().split(',', Qt::SkipEmptyParts);
    for (QString& j : joints) j = j.trimmed();
    if (joints.isEmpty() && !document_.selectedJoint().isEmpty())
      joints << document_.selectedJoint();
    document_.setStretch(joints, stretchFirst_->value(), stretchLast_->value(),
                         stretchFactor_->value(), endPointOptions());
  });
  connect(apply, &QPushButton::clicked, this, [this] {
    document_.setExaggeration(mode_->currentData().toString(), sigma_->value(), amount_->value(),
                              keepFeet_->isChecked());
  });
  connect(remove, &QPushButton::clicked, &document_, &Document::removeExaggeration);
  connect(sigma_, &QDoubleSpinBox::valueChanged, &document_, &Document::setResponseSigmaS);
  connect(&document_, &Document::responseSigmaChanged, this, [this](double sigma) {
    sigma_->blockSignals(true);
    sigma_->setValue(sigma);
    sigma_->blockSignals(false);
  });
  connect(&document_.session(), &Session::built, this, &ExaggerationPanel::onBuilt);
}

edits::EndPointOptions ExaggerationPanel::endPointOptions() const {
  return {sigma1_->value(), sigma2_->value(), keepFeet_->isChecked()};
}

void ExaggerationPanel::onBuilt() {
  const int last = std::max(0, document_.frameCount() - 1);
  if (stretchLast_->maximum() != last) {  // a new take
    stretchFirst_->setRange(0, last);
    stretchLast_->setRange(0, last);
    stretchLast_->setValue(last);
  }
}

}  // namespace trajex::gui
