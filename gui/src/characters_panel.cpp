#include "characters_panel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QListWidget>
#include <QPushButton>
#include <QVBoxLayout>

#include "choice_box.h"
#include "document.h"
#include "skeleton_prompt.h"
#include "trajex/core/io/formats.h"
#include "trajex/core/retarget.h"

namespace trajex::gui {

CharactersPanel::CharactersPanel(Document& document, QWidget* parent)
    : QWidget(parent), document_(document) {
  auto* layout = new QVBoxLayout(this);
  list_ = new QListWidget(this);
  layout->addWidget(list_);
  auto* addRow = new QHBoxLayout();
  auto* addTake = new QPushButton("Add take…", this);
  addRow->addWidget(addTake);
  auto* remove = new QPushButton("Remove", this);
  addRow->addWidget(remove);
  layout->addLayout(addRow);
  auto* childForm = new QFormLayout();
  age_ = new QDoubleSpinBox(this);
  age_->setRange(2, 17);
  age_->setValue(6);
  age_->setSuffix(" years");
  childForm->addRow("Child age", age_);
  method_ = new QComboBox(this);
  addChoices<core::RetargetMethod>(method_);
  childForm->addRow("Method", method_);
  auto* addChild = new QPushButton("Add child of the first take", this);
  childForm->addRow(addChild);
  layout->addLayout(childForm);
  auto* place = new QFormLayout();
  auto spin = [&](double lo, double hi, const QString& suffix) {
    auto* b = new QDoubleSpinBox(this);
    b->setRange(lo, hi);
    b->setDecimals(2);
    b->setSuffix(suffix);
    return b;
  };
  // In the length unit the user chose (View ▸ Units); the scene keeps the take's.
  offsetX_ = spin(-1e6, 1e6, "");
  offsetZ_ = spin(-1e6, 1e6, "");
  heading_ = spin(-360, 360, "°");
  timeOffset_ = spin(-600, 600, " s");
  place->addRow("Offset x", offsetX_);
  place->addRow("Offset z", offsetZ_);
  place->addRow("Heading", heading_);
  place->addRow("Time offset", timeOffset_);
  auto* placeButton = new QPushButton("Place", this);
  place->addRow(placeButton);
  layout->addLayout(place);

  connect(list_, &QListWidget::currentRowChanged, this, &CharactersPanel::showPlacement);
  connect(addTake, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(
        this, "Add a take", QString(),
        QString("Takes (%1)").arg(QString::fromStdString(core::io::takeFilePatterns())));
    if (path.isEmpty()) return;
    if (const std::optional<std::string> skeleton = skeletonFor(path, this))
      document_.addTake(path, *skeleton);
  });
  connect(remove, &QPushButton::clicked, this,
          [this] { document_.removeCharacter(list_->currentRow()); });
  connect(addChild, &QPushButton::clicked, this,
          [this] { document_.addChild(age_->value(), method_->currentText()); });
  connect(placeButton, &QPushButton::clicked, this, [this] {
    const double shown = lengthScale(list_->currentRow());
    document_.placeCharacter(list_->currentRow(), offsetX_->value() / shown,
                             offsetZ_->value() / shown, heading_->value(), timeOffset_->value());
  });
  connect(&document_.session(), &Session::built, this, &CharactersPanel::refresh);
  connect(&document_, &Document::unitsChanged, this,
          [this] { showPlacement(list_->currentRow()); });
  showPlacement(-1);
}

double CharactersPanel::lengthScale(int row) const {
  // A character's offset is in its own take's unit.
  const Build* b = document_.build();
  const double metresPerUnit = b && row >= 0 && row < static_cast<int>(b->characters.size())
                                   ? b->characters[row].take.skeleton.lengthUnit().metresPerUnit
                                   : document_.metresPerUnit();
  return document_.units().lengthScale(metresPerUnit);
}

int CharactersPanel::currentCharacter() const {
  return std::max(0, list_->currentRow());
}

void CharactersPanel::showPlacement(int row) {
  const QString suffix = QString(" ") + document_.units().lengthName();
  const int decimals = document_.units().length == LengthDisplay::Metres ? 3 : 1;
  for (QDoubleSpinBox* b : {offsetX_, offsetZ_}) {
    b->setSuffix(suffix);
    b->setDecimals(decimals);
  }
  const auto& cs = document_.scene().characters;
  if (row < 0 || row >= static_cast<int>(cs.size())) return;
  const double shown = lengthScale(row);
  offsetX_->setValue(cs[row].offset[0] * shown);
  offsetZ_->setValue(cs[row].offset[2] * shown);
  heading_->setValue(cs[row].headingDeg);
  timeOffset_->setValue(cs[row].timeOffsetS);
}

void CharactersPanel::refresh() {
  const int row = list_->currentRow();
  list_->clear();
  const Build* b = document_.build();
  const auto& characters = document_.scene().characters;
  for (std::size_t i = 0; i < characters.size(); ++i) {
    QString text = QString::fromStdString(characters[i].name);
    if (b && i < b->characters.size())
      text += " — " + QString::fromStdString(b->characters[i].summary);
    list_->addItem(text);
  }
  list_->setCurrentRow(std::clamp(row, 0, list_->count() - 1));
}

}  // namespace trajex::gui
