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
#include <cmath>

#include "choice_box.h"
#include "document.h"
#include "trajex/core/filter_modes.h"
#include "trajex/core/log_kernel.h"

namespace trajex::gui {

ExaggerationPanel::ExaggerationPanel(Document& document, QWidget* parent)
    : QWidget(parent), document_(document) {
  auto* form = new QFormLayout(this);
  // What the scene does now, first: the filter or the end points (one replaces the other).
  inEffect_ = new QLabel(this);
  inEffect_->setWordWrap(true);
  inEffect_->setObjectName("inEffect");
  inEffect_->setFrameShape(QFrame::StyledPanel);
  inEffect_->setMargin(3);
  form->addRow(inEffect_);
  mode_ = new QComboBox(this);
  addChoices<core::FilterMode>(mode_);
  form->addRow("Filter", mode_);
  sigma_ = new QDoubleSpinBox(this);
  sigma_->setObjectName("sigma");
  sigma_->setToolTip("The filter's width: motion faster than about σ is exaggerated");
  form->addRow("σ", sigma_);
  // The cartoon amplitude A (s²) as a multiple of σ², so the default reads 1 and one step up
  // exaggerates more, whatever σ is.
  strength_ = new QDoubleSpinBox(this);
  strength_->setObjectName("exaggeration");
  strength_->setRange(0.05, 20);
  strength_->setDecimals(2);
  strength_->setSingleStep(0.1);
  strength_->setValue(1);
  strength_->setPrefix("× ");
  strength_->setToolTip(
      "Cartoon filter: x − A·(x ∗ G″σ) with A = this × σ² (s²). 1 (the default) makes a bump "
      "of width σ 74 % taller; 2 about 150 %. The seed filter moves end points and ignores it.");
  form->addRow("Exaggeration", strength_);
  keepFeet_ = new QCheckBox("Keep planted feet", this);
  keepFeet_->setChecked(true);
  form->addRow(keepFeet_);
  surface_ = new QCheckBox("Body surface", this);
  surface_->setObjectName("surface");
  surface_->setToolTip(
      "With bodies shown (View ▸ Show bodies): the filter squashes and stretches the first "
      "character's body itself, filtering its skinned vertices' paths, while its skeleton moves "
      "as captured (no IK). The status bar gives the volume change and any flipped triangles.");
  form->addRow(surface_);
  auto* buttons = new QHBoxLayout();
  auto* apply = new QPushButton("Apply", this);
  auto* remove = new QPushButton("Remove", this);
  buttons->addWidget(apply);
  buttons->addWidget(remove);
  form->addRow(buttons);
  // End points instead of the whole-take filter (the exaggeration paper's stretch).
  stretchJoints_ = new QLineEdit(this);
  stretchJoints_->setObjectName("stretchJoints");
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
  sigma1_->setObjectName("sigma1");
  sigma2_->setObjectName("sigma2");
  for (QDoubleSpinBox* b : {sigma1_, sigma2_}) {
    // The lowest value reads "auto": two widths chosen per joint to bracket its target.
    b->setSpecialValueText("auto");
    widths->addWidget(b);
  }
  sigma1_->setToolTip(
      "The end points of the inverted-LoG filter for widths in this range lie near one line; a "
      "target is reached by interpolating between the two. \"auto\" picks two that bracket "
      "each target, so the end point is never extrapolated.");
  form->addRow("σ range", widths);
  auto* stretch = new QPushButton("Stretch end points", this);
  form->addRow(stretch);
  stretch->setToolTip(
      "Replaces the filter. The result is solved with IK so bones keep their lengths; the plots "
      "show the change before and after. After a stretch, Ctrl-drag a red handle in the 3D "
      "view to put that end point anywhere.");
  showUnits();

  connect(stretch, &QPushButton::clicked, this, [this] {
    QStringList joints = stretchJoints_->text().split(',', Qt::SkipEmptyParts);
    for (QString& j : joints) j = j.trimmed();
    if (joints.isEmpty() && !document_.selectedJoint().isEmpty())
      joints << document_.selectedJoint();
    document_.setStretch(joints, stretchFirst_->value(), stretchLast_->value(),
                         stretchFactor_->value(), endPointOptions());
  });
  connect(apply, &QPushButton::clicked, this, [this] {
    const double sigma = sigmaSeconds();
    document_.setExaggeration(mode_->currentData().toString(), sigma,
                              strength_->value() * sigma * sigma, keepFeet_->isChecked());
  });
  connect(remove, &QPushButton::clicked, &document_, &Document::removeExaggeration);
  connect(surface_, &QCheckBox::toggled, &document_, &Document::setExaggerateSurface);
  connect(sigma_, &QDoubleSpinBox::valueChanged, this, [this] {
    if (!showing_) document_.setResponseSigmaS(sigmaSeconds());
  });
  connect(&document_, &Document::responseSigmaChanged, this, [this](double sigma) {
    if (std::abs(sigmaSeconds() - sigma) < 1e-9) return;
    showing_ = true;
    sigma_->setValue(shownUnits_.sigmaShown(sigma, shownFrameTime_));
    showing_ = false;
  });
  connect(&document_, &Document::unitsChanged, this, &ExaggerationPanel::showUnits);
  connect(&document_.session(), &Session::built, this, &ExaggerationPanel::onBuilt);
}

// The σ boxes hold values in the units (and for the frame time) they were last shown with.
double ExaggerationPanel::shownSigma(const std::string& text) const {
  if (text.empty()) return 0;
  return shownUnits_.sigmaShown(core::Sigma::parse(text).seconds(1.0 / shownFrameTime_),
                                shownFrameTime_);
}

double ExaggerationPanel::sigmaSeconds() const {
  return shownUnits_.sigmaSeconds(sigma_->value(), shownFrameTime_);
}

edits::EndPointOptions ExaggerationPanel::endPointOptions() const {
  // The scene takes the σ range in frames.
  auto frames = [&](const QDoubleSpinBox* b) {
    return b->value() <= b->minimum()
               ? 0.0
               : shownUnits_.sigmaSeconds(b->value(), shownFrameTime_) / shownFrameTime_;
  };
  return {frames(sigma1_), frames(sigma2_), keepFeet_->isChecked()};
}

void ExaggerationPanel::showUnits() {
  // σ boxes in seconds or frames with the unit always shown; values kept across the change.
  const DisplayUnits& u = document_.units();
  const double dt = document_.frameTime();
  const double seconds = document_.responseSigmaS();
  const edits::EndPointOptions range = endPointOptions();
  showing_ = true;
  const bool inSeconds = u.sigma == SigmaDisplay::Seconds;
  // Four decimals of a second: a width in frames at 120 fps (1/120 s) shows and goes back as it
  // was.
  sigma_->setDecimals(inSeconds ? 4 : 1);
  sigma_->setSingleStep(inSeconds ? 0.01 : 1);
  sigma_->setRange(inSeconds ? 0.01 : 1, inSeconds ? 2.0 : 2.0 / dt);
  sigma_->setSuffix(inSeconds ? " s" : " frames");
  sigma_->setValue(u.sigmaShown(seconds, dt));
  for (QDoubleSpinBox* b : {sigma1_, sigma2_}) {
    b->setDecimals(inSeconds ? 4 : 2);
    b->setSingleStep(inSeconds ? 0.001 : 0.1);
    b->setRange(0, inSeconds ? 20 * dt : 20);
    b->setSuffix(inSeconds ? " s" : " frames");
  }
  auto shownWidth = [&](double frames) { return frames > 0 ? u.sigmaShown(frames * dt, dt) : 0.0; };
  sigma1_->setValue(shownWidth(range.sigma1Frames));
  sigma2_->setValue(shownWidth(range.sigma2Frames));
  shownUnits_ = u;
  shownFrameTime_ = dt;
  showing_ = false;
  showInEffect();
}

void ExaggerationPanel::showInEffect() {
  const auto& characters = document_.scene().characters;
  const double dt = document_.frameTime();
  const DisplayUnits& u = document_.units();
  auto width = [&](const std::string& text) {
    return QString("%1 %2").arg(shownSigma(text), 0, 'g', 4).arg(u.sigmaName());
  };
  QString text = "In effect: the take as recorded.";
  if (!characters.empty() && characters[0].exaggerate) {
    const scene::ExaggerateSpec& e = *characters[0].exaggerate;
    const QString feet = e.keepFeet ? ", planted feet kept" : "";
    QStringList joints;
    for (const auto& j : e.joints) joints << QString::fromStdString(j);
    for (const auto& t : e.targets) joints << QString::fromStdString(t.first);
    const QString frames = QString("frames %1–%2")
                               .arg(e.first)
                               .arg(e.last < 0 ? std::max(0, document_.frameCount() - 1) : e.last);
    if (e.stretch > 0)
      text = QString(
                 "In effect: end points of %1 stretched × %2 over %3, instead of the "
                 "filter%4.")
                 .arg(joints.join(", "))
                 .arg(e.stretch)
                 .arg(frames, feet);
    else if (!e.targets.empty())
      text = QString(
                 "In effect: end points of %1 moved to dragged targets over %2, instead of "
                 "the filter%3.")
                 .arg(joints.join(", "), frames, feet);
    else {
      const double sigma = core::Sigma::parse(e.sigma).seconds(1.0 / dt);
      const double amount = e.amount > 0 ? e.amount : sigma * sigma;
      const QString mode = QString::fromStdString(std::string(core::choiceName(e.mode)));
      text = core::choiceRow(e.mode).takesAmount
                 ? QString("In effect: %1 filter, σ %2, exaggeration × %3 (A = %4 s²)%5.")
                       .arg(mode, width(e.sigma))
                       .arg(amount / (sigma * sigma), 0, 'f', 2)
                       .arg(amount, 0, 'g', 3)
                       .arg(feet)
                 : QString("In effect: %1 filter, σ %2%3.").arg(mode, width(e.sigma), feet);
    }
  }
  inEffect_->setText(text);
  fitInEffect();
}

void ExaggerationPanel::fitInEffect() {
  // A wrapped label's height for its width is no minimum to the dock's layout: in a window 720
  // pixels tall, three lines of it were cut at the top and bottom.
  inEffect_->setMinimumHeight(inEffect_->heightForWidth(inEffect_->width()));
}

void ExaggerationPanel::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  fitInEffect();
}

void ExaggerationPanel::showScene() {
  // The panel shows what the scene holds when it changes from elsewhere (a loaded scene, an
  // undo), not on every rebuild: unapplied values typed here stay until then.
  const auto& characters = document_.scene().characters;
  const std::optional<scene::ExaggerateSpec> now =
      characters.empty() ? std::nullopt : characters[0].exaggerate;
  if (now == shownScene_) return;
  shownScene_ = now;
  if (!now) return;
  const double dt = shownFrameTime_;
  showing_ = true;
  keepFeet_->setChecked(now->keepFeet);
  if (now->movesEndPoints()) {
    QStringList joints;
    for (const auto& j : now->joints) joints << QString::fromStdString(j);
    // Dragged end points name their joints with their targets.
    if (now->joints.empty())
      for (const auto& [joint, target] : now->targets)
        if (!joints.contains(QString::fromStdString(joint)))
          joints << QString::fromStdString(joint);
    stretchJoints_->setText(joints.join(","));
    stretchFirst_->setValue(now->first);
    stretchLast_->setValue(now->last < 0 ? stretchLast_->maximum() : now->last);
    if (now->stretch > 0) stretchFactor_->setValue(now->stretch);
    sigma1_->setValue(shownSigma(now->sigma1));
    sigma2_->setValue(shownSigma(now->sigma2));
  } else {
    const int mode =
        mode_->findData(QString::fromStdString(std::string(core::choiceName(now->mode))));
    if (mode >= 0) mode_->setCurrentIndex(mode);
    const double sigma = core::Sigma::parse(now->sigma).seconds(1.0 / dt);
    sigma_->setValue(shownSigma(now->sigma));
    strength_->setValue(now->amount > 0 ? now->amount / (sigma * sigma) : 1.0);
  }
  showing_ = false;
  if (!now->movesEndPoints()) document_.setResponseSigmaS(sigmaSeconds());  // the plots' σ too
}

void ExaggerationPanel::onBuilt() {
  const int last = std::max(0, document_.frameCount() - 1);
  if (stretchLast_->maximum() != last) {  // a new take
    stretchFirst_->setRange(0, last);
    stretchLast_->setRange(0, last);
    stretchLast_->setValue(last);
  }
  if (std::abs(document_.frameTime() - shownFrameTime_) > 1e-12) showUnits();
  showScene();
  showInEffect();
}

}  // namespace trajex::gui
