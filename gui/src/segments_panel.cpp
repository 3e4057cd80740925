#include "segments_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "choice_box.h"
#include "document.h"
#include "trajex/segmentation/segment_take.h"

namespace trajex::gui {

SegmentsPanel::SegmentsPanel(Document& document, QWidget* parent)
    : QWidget(parent), document_(document) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout();
  method_ = new QComboBox(this);
  addChoices<segmentation::SegmentMethod>(method_);
  form->addRow("Method", method_);
  minLength_ = new QDoubleSpinBox(this);
  minLength_->setRange(0.2, 60);
  const segmentation::CutOptions defaults;
  minLength_->setValue(defaults.minSegmentS);
  minLength_->setSuffix(" s");
  form->addRow("Shortest segment", minLength_);
  threshold_ = new QDoubleSpinBox(this);
  // In the cue's own units: how far the motion's mean moved in units of its spread.
  threshold_->setRange(0, 20);
  threshold_->setSingleStep(0.1);
  threshold_->setValue(defaults.threshold);
  threshold_->setToolTip(
      "Least significance of a cut: how far the motion's mean moves at the cut, in units of "
      "its own spread");
  form->addRow("Threshold", threshold_);
  joinTransitions_ = new QCheckBox("Join transitions", this);
  joinTransitions_->setObjectName("joinTransitions");
  joinTransitions_->setChecked(defaults.transitions.join);
  joinTransitions_->setToolTip(
      "A sit-down, a stand-up or a settling into a pose joins the activity it leads into: its "
      "two cuts become one where it begins");
  form->addRow(joinTransitions_);
  auto* run = new QPushButton("Segment the first take", this);
  form->addRow(run);
  layout->addLayout(form);
  table_ = new QTableWidget(0, 4, this);
  table_->setHorizontalHeaderLabels({"Start", "End", "Seconds", "Label"});
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  layout->addWidget(table_);
  auto* edits = new QHBoxLayout();
  auto* merge = new QPushButton("Merge with next", this);
  auto* split = new QPushButton("Split here", this);
  auto* remove = new QPushButton("Delete", this);
  edits->addWidget(merge);
  edits->addWidget(split);
  edits->addWidget(remove);
  layout->addLayout(edits);
  auto* exports = new QHBoxLayout();
  auto* csv = new QPushButton("CSV…", this);
  auto* json = new QPushButton("JSON…", this);
  auto* clips = new QPushButton("Clips…", this);
  auto* compareButton = new QPushButton("Compare…", this);
  for (auto* b : {csv, json, clips, compareButton}) exports->addWidget(b);
  layout->addLayout(exports);
  evaluation_ = new QLabel(this);
  evaluation_->setWordWrap(true);
  layout->addWidget(evaluation_);

  connect(run, &QPushButton::clicked, this, [this] {
    document_.runSegmentation(method_->currentText(), minLength_->value(), threshold_->value(),
                              joinTransitions_->isChecked());
  });
  connect(merge, &QPushButton::clicked, this,
          [this] { document_.mergeSegmentWithNext(table_->currentRow()); });
  connect(split, &QPushButton::clicked, this,
          [this] { document_.splitSegmentAt(document_.frame()); });
  connect(remove, &QPushButton::clicked, this,
          [this] { document_.deleteSegment(table_->currentRow()); });
  connect(table_, &QTableWidget::cellClicked, this, [this](int row, int) {
    const auto& segments = document_.session().segments();
    if (row >= 0 && row < static_cast<int>(segments.size()))
      document_.setFrame(segments[row].first);
  });
  connect(table_, &QTableWidget::cellChanged, this, [this](int row, int column) {
    if (refreshing_ || column != 3) return;
    document_.renameSegment(row, table_->item(row, 3)->text());
  });
  connect(csv, &QPushButton::clicked, this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, "Segments CSV", QString(), "CSV (*.csv)");
    if (!p.isEmpty()) document_.exportSegmentsCsv(p);
  });
  connect(json, &QPushButton::clicked, this, [this] {
    const QString p =
        QFileDialog::getSaveFileName(this, "Segments JSON", QString(), "JSON (*.json)");
    if (!p.isEmpty()) document_.exportSegmentsJson(p);
  });
  connect(clips, &QPushButton::clicked, this, [this] {
    const QString p = QFileDialog::getExistingDirectory(this, "Folder for the clips");
    if (!p.isEmpty()) document_.exportClips(p);
  });
  connect(compareButton, &QPushButton::clicked, this, [this] {
    const QString labels =
        QFileDialog::getOpenFileName(this, "Label file", QString(), "CSV (*.csv)");
    if (labels.isEmpty() || document_.scene().characters.empty()) return;
    bool ok = false;
    const QString trial = QInputDialog::getText(
        this, "Trial", "Trial in the label file:", QLineEdit::Normal,
        QFileInfo(QString::fromStdString(document_.scene().characters[0].file)).completeBaseName(),
        &ok);
    if (ok) compare(labels, trial, 1.0);
  });
  connect(&document_.session(), &Session::segmentsChanged, this, &SegmentsPanel::refresh);
  connect(&document_, &Document::labelsChanged, this,
          [this] { evaluation_->setText(document_.labelScore()); });
}

QString SegmentsPanel::compare(const QString& labels, const QString& trial, double toleranceS) {
  return document_.compareWithLabels(labels, trial, toleranceS);
}

void SegmentsPanel::refresh() {
  refreshing_ = true;
  const auto& segments = document_.session().segments();
  const double dt = document_.frameTime();
  table_->setRowCount(static_cast<int>(segments.size()));
  for (int i = 0; i < static_cast<int>(segments.size()); ++i) {
    const auto& s = segments[i];
    auto cell = [&](int column, const QString& text, bool editable) {
      auto* item = new QTableWidgetItem(text);
      if (!editable) item->setFlags(item->flags() & ~Qt::ItemIsEditable);
      table_->setItem(i, column, item);
    };
    cell(0, QString::number(s.first), false);
    cell(1, QString::number(s.last), false);
    cell(2, QString("%1–%2").arg(s.first * dt, 0, 'f', 2).arg(s.last * dt, 0, 'f', 2), false);
    cell(3, QString::fromStdString(s.label), true);
  }
  refreshing_ = false;
}

}  // namespace trajex::gui
