// The exaggeration, characters and segmentation panels of the main window, and the edits they
// make (each one an undo command).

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
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QStatusBar>
#include <QTableWidget>
#include <QUndoStack>
#include <QVBoxLayout>
#include <filesystem>

#include "main_window.h"
#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/segmentation/segment_take.h"
#include "trajex/segmentation/segments_io.h"
#include "undo_commands.h"

namespace trajex::gui {

namespace fs = std::filesystem;

QWidget* MainWindow::buildExaggerationPanel() {
  auto* panel = new QWidget(this);
  auto* form = new QFormLayout(panel);
  modeBox_ = new QComboBox(panel);
  for (const core::FilterModeRow& row : core::kFilterModes)
    modeBox_->addItem(QString::fromUtf8(row.name.data(), static_cast<qsizetype>(row.name.size())),
                      QString::fromUtf8(row.name.data(), static_cast<qsizetype>(row.name.size())));
  modeBox_->setToolTip(
      "cartoon: x − A·(x ⊗ G''σ) (Wang et al. 2006); seed: j ⊗ −LoGσ, moved to "
      "start where the joint starts");
  form->addRow("Filter", modeBox_);
  sigmaBox_ = new QDoubleSpinBox(panel);
  sigmaBox_->setRange(0.01, 2.0);
  sigmaBox_->setSingleStep(0.01);
  sigmaBox_->setDecimals(3);
  sigmaBox_->setSuffix(" s");
  sigmaBox_->setValue(0.1);
  form->addRow("σ", sigmaBox_);
  amountBox_ = new QDoubleSpinBox(panel);
  amountBox_->setRange(0, 1);
  amountBox_->setDecimals(4);
  amountBox_->setSingleStep(0.002);
  amountBox_->setSpecialValueText("σ² (default)");
  amountBox_->setSuffix(" s²");
  form->addRow("Amount A", amountBox_);
  keepFeetBox_ = new QCheckBox("Keep planted feet", panel);
  keepFeetBox_->setChecked(true);
  form->addRow(keepFeetBox_);
  auto* buttons = new QHBoxLayout();
  auto* apply = new QPushButton("Apply", panel);
  auto* remove = new QPushButton("Remove", panel);
  buttons->addWidget(apply);
  buttons->addWidget(remove);
  form->addRow(buttons);
  // End points instead of the whole-take filter (the exaggeration paper's stretch).
  stretchJoints_ = new QLineEdit(panel);
  stretchJoints_->setPlaceholderText("joints, e.g. rwrist,lwrist (default: the selected joint)");
  form->addRow("End points of", stretchJoints_);
  auto* frames = new QHBoxLayout();
  stretchFirst_ = new QSpinBox(panel);
  stretchLast_ = new QSpinBox(panel);
  for (QSpinBox* b : {stretchFirst_, stretchLast_}) {
    b->setRange(0, 0);
    frames->addWidget(b);
  }
  form->addRow("Over frames", frames);
  stretchFactor_ = new QDoubleSpinBox(panel);
  stretchFactor_->setRange(0.05, 20);
  stretchFactor_->setValue(2);
  stretchFactor_->setSingleStep(0.25);
  stretchFactor_->setSuffix(" × chord");
  form->addRow("Stretch", stretchFactor_);
  auto* widths = new QHBoxLayout();
  sigma1Box_ = new QDoubleSpinBox(panel);
  sigma2Box_ = new QDoubleSpinBox(panel);
  for (QDoubleSpinBox* b : {sigma1Box_, sigma2Box_}) {
    b->setRange(0.1, 20);
    b->setDecimals(2);
    b->setSingleStep(0.1);
    b->setSuffix(" frames");
    widths->addWidget(b);
  }
  sigma1Box_->setValue(0.4);
  sigma2Box_->setValue(1.0);
  sigma1Box_->setToolTip(
      "The end points of the inverted-LoG filter for widths in this range lie "
      "near one line; a target is reached by interpolating between the two.");
  form->addRow("σ range", widths);
  auto* stretch = new QPushButton("Stretch end points", panel);
  form->addRow(stretch);
  connect(stretch, &QPushButton::clicked, this, [this] {
    QStringList joints = stretchJoints_->text().split(',', Qt::SkipEmptyParts);
    for (QString& j : joints) j = j.trimmed();
    if (joints.isEmpty() && !selectedJoint_.isEmpty()) joints << selectedJoint_;
    setStretch(joints, stretchFirst_->value(), stretchLast_->value(), stretchFactor_->value());
  });
  auto* note = new QLabel(
      "The result is solved with IK so bones keep their lengths; the plots show the change "
      "before and after. After a stretch, Ctrl-drag a red handle in the 3D view to put that "
      "end point anywhere.",
      panel);
  note->setWordWrap(true);
  form->addRow(note);
  connect(apply, &QPushButton::clicked, this, [this] {
    setExaggeration(modeBox_->currentData().toString(), sigmaBox_->value(), amountBox_->value(),
                    keepFeetBox_->isChecked());
  });
  connect(remove, &QPushButton::clicked, this, &MainWindow::removeExaggeration);
  connect(sigmaBox_, &QDoubleSpinBox::valueChanged, this, [this] { rebuildPlots(); });
  return panel;
}

void MainWindow::setExaggeration(const QString& mode, double sigmaS, double amount, bool keepFeet) {
  if (session_.scene().characters.empty()) return;
  scene::Scene after = session_.scene();
  scene::ExaggerateSpec e;
  try {
    e.mode = core::parseChoice<core::FilterMode>(mode.toStdString(), "filter");
  } catch (const core::InputError& ex) {
    fail("Cannot exaggerate", QString::fromStdString(ex.what()));
    return;
  }
  e.sigma = QString::number(sigmaS, 'g', 6).toStdString() + "s";
  e.amount = core::choiceRow(e.mode).takesAmount ? amount : 0;
  e.keepFeet = keepFeet;
  after.characters[0].exaggerate = e;
  sigmaBox_->blockSignals(true);
  sigmaBox_->setValue(sigmaS);
  sigmaBox_->blockSignals(false);
  undo_->push(new SceneCommand(&session_, session_.scene(), after,
                               QString("Exaggerate (%1, σ %2 s)").arg(mode).arg(sigmaS)));
}

void MainWindow::setStretch(const QStringList& joints, int first, int last, double factor) {
  if (session_.scene().characters.empty() || joints.isEmpty()) return;
  scene::Scene after = session_.scene();
  scene::ExaggerateSpec e;
  e.keepFeet = keepFeetBox_->isChecked();
  e.stretch = factor;
  e.sigma1 = QString::number(sigma1Box_->value(), 'g', 6).toStdString() + "f";
  e.sigma2 = QString::number(sigma2Box_->value(), 'g', 6).toStdString() + "f";
  for (const QString& j : joints) e.joints.push_back(j.toStdString());
  e.first = first;
  e.last = last;
  after.characters[0].exaggerate = e;
  undo_->push(new SceneCommand(
      &session_, session_.scene(), after,
      QString("Stretch %1 ×%2 over %3:%4").arg(joints.join(",")).arg(factor).arg(first).arg(last)));
}

void MainWindow::setTargets(const std::vector<std::pair<std::string, Eigen::Vector3d>>& targets,
                            int first, int last) {
  if (session_.scene().characters.empty() || targets.empty()) return;
  scene::Scene after = session_.scene();
  scene::ExaggerateSpec e;
  e.keepFeet = keepFeetBox_->isChecked();
  e.first = first;
  e.last = last;
  e.sigma1 = QString::number(sigma1Box_->value(), 'g', 6).toStdString() + "f";
  e.sigma2 = QString::number(sigma2Box_->value(), 'g', 6).toStdString() + "f";
  for (const auto& [joint, p] : targets) e.targets.push_back({joint, {p.x(), p.y(), p.z()}});
  after.characters[0].exaggerate = e;
  undo_->push(new SceneCommand(&session_, session_.scene(), after, "Move end points"));
}

void MainWindow::removeExaggeration() {
  if (session_.scene().characters.empty() || !session_.scene().characters[0].exaggerate) return;
  scene::Scene after = session_.scene();
  after.characters[0].exaggerate.reset();
  undo_->push(new SceneCommand(&session_, session_.scene(), after, "Remove the exaggeration"));
}

QWidget* MainWindow::buildCharactersPanel() {
  auto* panel = new QWidget(this);
  auto* layout = new QVBoxLayout(panel);
  characterList_ = new QListWidget(panel);
  layout->addWidget(characterList_);
  auto* addRow = new QHBoxLayout();
  auto* addTakeButton = new QPushButton("Add take…", panel);
  addRow->addWidget(addTakeButton);
  auto* removeButton = new QPushButton("Remove", panel);
  addRow->addWidget(removeButton);
  layout->addLayout(addRow);
  auto* childForm = new QFormLayout();
  ageBox_ = new QDoubleSpinBox(panel);
  ageBox_->setRange(2, 17);
  ageBox_->setValue(6);
  ageBox_->setSuffix(" years");
  childForm->addRow("Child age", ageBox_);
  retargetMethodBox_ = new QComboBox(panel);
  for (const core::RetargetMethodRow& row : core::kRetargetMethods)
    retargetMethodBox_->addItem(
        QString::fromUtf8(row.name.data(), static_cast<qsizetype>(row.name.size())));
  retargetMethodBox_->setToolTip(
      "naive: scaled; velocity: travel scaled by the speed ratio "
      "(Froude); sync: steps stretched to keep pace");
  childForm->addRow("Method", retargetMethodBox_);
  auto* addChildButton = new QPushButton("Add child of the first take", panel);
  childForm->addRow(addChildButton);
  layout->addLayout(childForm);
  auto* place = new QFormLayout();
  auto spin = [&](double lo, double hi, const QString& suffix) {
    auto* b = new QDoubleSpinBox(panel);
    b->setRange(lo, hi);
    b->setDecimals(2);
    b->setSuffix(suffix);
    return b;
  };
  offsetX_ = spin(-1e4, 1e4, " units");
  offsetZ_ = spin(-1e4, 1e4, " units");
  heading_ = spin(-360, 360, "°");
  timeOffset_ = spin(-600, 600, " s");
  place->addRow("Offset x", offsetX_);
  place->addRow("Offset z", offsetZ_);
  place->addRow("Heading", heading_);
  place->addRow("Time offset", timeOffset_);
  auto* placeButton = new QPushButton("Place", panel);
  place->addRow(placeButton);
  layout->addLayout(place);
  connect(characterList_, &QListWidget::currentRowChanged, this, [this](int row) {
    const auto& cs = session_.scene().characters;
    if (row < 0 || row >= static_cast<int>(cs.size())) return;
    offsetX_->setValue(cs[row].offset[0]);
    offsetZ_->setValue(cs[row].offset[2]);
    heading_->setValue(cs[row].headingDeg);
    timeOffset_->setValue(cs[row].timeOffsetS);
  });
  connect(addTakeButton, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(
        this, "Add a take", QString(),
        QString("Takes (%1)").arg(QString::fromStdString(core::io::takeFilePatterns())));
    if (!path.isEmpty()) addTake(path);
  });
  connect(removeButton, &QPushButton::clicked, this,
          [this] { removeCharacter(characterList_->currentRow()); });
  connect(addChildButton, &QPushButton::clicked, this,
          [this] { addChild(ageBox_->value(), retargetMethodBox_->currentText()); });
  connect(placeButton, &QPushButton::clicked, this, [this] {
    placeCharacter(characterList_->currentRow(), offsetX_->value(), offsetZ_->value(),
                   heading_->value(), timeOffset_->value());
  });
  return panel;
}

namespace {
std::string uniqueName(const scene::Scene& s, const std::string& base) {
  for (int i = 1;; ++i) {
    const std::string name = i == 1 ? base : base + " " + std::to_string(i);
    if (std::none_of(s.characters.begin(), s.characters.end(),
                     [&](const scene::CharacterSpec& c) { return c.name == name; }))
      return name;
  }
}
}  // namespace

void MainWindow::addChild(double age, const QString& method) {
  if (session_.scene().characters.empty()) return;
  scene::Scene after = session_.scene();
  scene::CharacterSpec child = after.characters[0];
  child.exaggerate.reset();
  child.name = uniqueName(after, "child");
  scene::RetargetSpec r;
  r.age = age;
  try {
    r.method = core::parseChoice<core::RetargetMethod>(method.toStdString(), "method");
  } catch (const core::InputError& ex) {
    fail("Cannot add a child", QString::fromStdString(ex.what()));
    return;
  }
  child.retarget = r;
  // Beside the first character, about 0.8 m to its side.
  const Build* b = session_.build();
  const double metres = b ? b->primary.skeleton.lengthUnit().metresPerUnit : 1;
  child.offset = {after.characters[0].offset[0], 0, after.characters[0].offset[2] - 0.8 / metres};
  after.characters.push_back(child);
  undo_->push(new SceneCommand(&session_, session_.scene(), after,
                               QString("Add a %1-year-old (%2)").arg(age).arg(method)));
}

void MainWindow::addTake(const QString& path) {
  try {
    core::io::readTake(path.toStdString());
  } catch (const std::exception& e) {
    fail("Cannot add " + QFileInfo(path).fileName(), QString::fromStdString(e.what()));
    return;
  }
  scene::Scene after = session_.scene();
  scene::CharacterSpec c;
  c.file = QFileInfo(path).absoluteFilePath().toStdString();
  c.name = uniqueName(after, QFileInfo(path).completeBaseName().toStdString());
  const Build* b = session_.build();
  const double metres = b ? b->primary.skeleton.lengthUnit().metresPerUnit : 1;
  c.offset = {0, 0, -1.0 * static_cast<double>(after.characters.size()) / metres};
  after.characters.push_back(c);
  undo_->push(
      new SceneCommand(&session_, session_.scene(), after, "Add " + QFileInfo(path).fileName()));
}

void MainWindow::placeCharacter(int index, double dx, double dz, double headingDeg,
                                double timeOffsetS) {
  scene::Scene after = session_.scene();
  if (index < 0 || index >= static_cast<int>(after.characters.size())) return;
  auto& c = after.characters[index];
  c.offset = {dx, c.offset[1], dz};
  c.headingDeg = headingDeg;
  c.timeOffsetS = timeOffsetS;
  undo_->push(new SceneCommand(&session_, session_.scene(), after,
                               QString("Place %1").arg(QString::fromStdString(c.name))));
}

void MainWindow::removeCharacter(int index) {
  scene::Scene after = session_.scene();
  if (index <= 0 || index >= static_cast<int>(after.characters.size())) return;  // not the first
  const std::string name = after.characters[index].name;
  after.characters.erase(after.characters.begin() + index);
  std::erase_if(after.contacts,
                [&](const scene::ContactSpec& c) { return c.a == name || c.b == name; });
  undo_->push(new SceneCommand(&session_, session_.scene(), after,
                               QString("Remove %1").arg(QString::fromStdString(name))));
}

void MainWindow::refreshCharactersList() {
  const int row = characterList_->currentRow();
  characterList_->clear();
  const Build* b = session_.build();
  for (std::size_t i = 0; i < session_.scene().characters.size(); ++i) {
    const auto& c = session_.scene().characters[i];
    QString text = QString::fromStdString(c.name);
    if (b && i < b->characters.size())
      text += " — " + QString::fromStdString(b->characters[i].summary);
    characterList_->addItem(text);
  }
  characterList_->setCurrentRow(std::clamp(row, 0, characterList_->count() - 1));
}

QWidget* MainWindow::buildSegmentationPanel() {
  auto* panel = new QWidget(this);
  auto* layout = new QVBoxLayout(panel);
  auto* form = new QFormLayout();
  segmentMethodBox_ = new QComboBox(panel);
  for (const segmentation::SegmentMethodRow& row : segmentation::kSegmentMethods)
    segmentMethodBox_->addItem(
        QString::fromUtf8(row.name.data(), static_cast<qsizetype>(row.name.size())));
  segmentMethodBox_->setToolTip(
      "log: LoG response novelty (default); bones: bone-length change; "
      "pca/ppca: Barbič et al. 2004 on joint rotations");
  form->addRow("Method", segmentMethodBox_);
  minLengthBox_ = new QDoubleSpinBox(panel);
  minLengthBox_->setRange(0.2, 60);
  minLengthBox_->setValue(3);
  minLengthBox_->setSuffix(" s");
  form->addRow("Shortest segment", minLengthBox_);
  thresholdBox_ = new QDoubleSpinBox(panel);
  thresholdBox_->setRange(0, 1);
  thresholdBox_->setSingleStep(0.05);
  thresholdBox_->setValue(0.4);
  form->addRow("Threshold", thresholdBox_);
  auto* run = new QPushButton("Segment the first take", panel);
  form->addRow(run);
  layout->addLayout(form);
  segmentTable_ = new QTableWidget(0, 4, panel);
  segmentTable_->setHorizontalHeaderLabels({"Start", "End", "Seconds", "Label"});
  segmentTable_->horizontalHeader()->setStretchLastSection(true);
  segmentTable_->setSelectionBehavior(QAbstractItemView::SelectRows);
  layout->addWidget(segmentTable_);
  auto* edits = new QHBoxLayout();
  auto* merge = new QPushButton("Merge with next", panel);
  auto* split = new QPushButton("Split here", panel);
  auto* remove = new QPushButton("Delete", panel);
  edits->addWidget(merge);
  edits->addWidget(split);
  edits->addWidget(remove);
  layout->addLayout(edits);
  auto* exports = new QHBoxLayout();
  auto* csv = new QPushButton("CSV…", panel);
  auto* json = new QPushButton("JSON…", panel);
  auto* clips = new QPushButton("Clips…", panel);
  auto* compare = new QPushButton("Compare…", panel);
  for (auto* b : {csv, json, clips, compare}) exports->addWidget(b);
  layout->addLayout(exports);
  evaluationLabel_ = new QLabel(panel);
  evaluationLabel_->setWordWrap(true);
  layout->addWidget(evaluationLabel_);
  connect(run, &QPushButton::clicked, this, [this] {
    runSegmentation(segmentMethodBox_->currentText(), minLengthBox_->value(),
                    thresholdBox_->value());
  });
  connect(merge, &QPushButton::clicked, this,
          [this] { mergeSegmentWithNext(segmentTable_->currentRow()); });
  connect(split, &QPushButton::clicked, this, [this] { splitSegmentAt(frame_); });
  connect(remove, &QPushButton::clicked, this,
          [this] { deleteSegment(segmentTable_->currentRow()); });
  connect(segmentTable_, &QTableWidget::cellClicked, this, [this](int row, int) {
    if (row >= 0 && row < static_cast<int>(session_.segments().size()))
      seek(session_.segments()[row].first);
  });
  connect(segmentTable_, &QTableWidget::cellChanged, this, [this](int row, int column) {
    if (refreshingTable_ || column != 3) return;
    renameSegment(row, segmentTable_->item(row, 3)->text());
  });
  connect(csv, &QPushButton::clicked, this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, "Segments CSV", QString(), "CSV (*.csv)");
    if (!p.isEmpty()) exportSegmentsCsv(p);
  });
  connect(json, &QPushButton::clicked, this, [this] {
    const QString p =
        QFileDialog::getSaveFileName(this, "Segments JSON", QString(), "JSON (*.json)");
    if (!p.isEmpty()) exportSegmentsJson(p);
  });
  connect(clips, &QPushButton::clicked, this, [this] {
    const QString p = QFileDialog::getExistingDirectory(this, "Folder for the clips");
    if (!p.isEmpty()) exportClips(p);
  });
  connect(compare, &QPushButton::clicked, this, [this] {
    const QString labels =
        QFileDialog::getOpenFileName(this, "Label file", QString(), "CSV (*.csv)");
    if (labels.isEmpty() || session_.scene().characters.empty()) return;
    bool ok = false;
    const QString trial = QInputDialog::getText(
        this, "Trial", "Trial in the label file:", QLineEdit::Normal,
        QFileInfo(QString::fromStdString(session_.scene().characters[0].file)).completeBaseName(),
        &ok);
    if (ok) compareWithLabels(labels, trial, 1.0);
  });
  return panel;
}

void MainWindow::runSegmentation(const QString& method, double minLengthS, double threshold) {
  const Build* b = session_.build();
  if (!b) return;
  try {
    segmentation::SegmentRequest request;
    request.method = core::parseChoice<segmentation::SegmentMethod>(method.toStdString(), "method");
    request.cuts.minSegmentS = minLengthS;
    request.cuts.threshold = threshold;
    segmentation::SegmentResult r = segmentation::segmentTake(
        b->primary.skeleton, b->primary.motion, b->primaryPositions, request);
    segmentation::Cue cue = std::move(r.cue);
    const std::vector<int> cuts = std::move(r.cuts);
    std::vector<SegmentEntry> after;
    for (const auto& s : segmentation::segmentsFromCuts(cuts, b->primary.motion.frameCount(), cue))
      after.push_back({s.first, s.last, "segment " + std::to_string(after.size())});
    session_.setCue(std::move(cue));
    undo_->push(
        new SegmentsCommand(&session_, session_.segments(), after,
                            QString("Segment (%1): %2 segments").arg(method).arg(after.size())));
  } catch (const std::exception& e) {
    fail("Cannot segment", QString::fromStdString(e.what()));
  }
}

void MainWindow::mergeSegmentWithNext(int index) {
  auto after = session_.segments();
  if (index < 0 || index + 1 >= static_cast<int>(after.size())) return;
  after[index].last = after[index + 1].last;
  after.erase(after.begin() + index + 1);
  undo_->push(new SegmentsCommand(&session_, session_.segments(), after, "Merge segments"));
}

void MainWindow::splitSegmentAt(int frame) {
  auto after = session_.segments();
  for (std::size_t i = 0; i < after.size(); ++i)
    if (frame > after[i].first && frame <= after[i].last) {
      SegmentEntry second{frame, after[i].last, after[i].label + " (2)"};
      after[i].last = frame - 1;
      after.insert(after.begin() + static_cast<std::ptrdiff_t>(i) + 1, second);
      undo_->push(new SegmentsCommand(&session_, session_.segments(), after,
                                      QString("Split at frame %1").arg(frame)));
      return;
    }
}

void MainWindow::deleteSegment(int index) {
  // A segment's frames go to its neighbour: segments always cover the take.
  auto after = session_.segments();
  if (index < 0 || index >= static_cast<int>(after.size()) || after.size() < 2) return;
  if (index > 0)
    after[index - 1].last = after[index].last;
  else
    after[1].first = after[0].first;
  after.erase(after.begin() + index);
  undo_->push(new SegmentsCommand(&session_, session_.segments(), after, "Delete a segment"));
}

void MainWindow::renameSegment(int index, const QString& label) {
  auto after = session_.segments();
  if (index < 0 || index >= static_cast<int>(after.size()) ||
      after[index].label == label.toStdString())
    return;
  after[index].label = label.toStdString();
  undo_->push(new SegmentsCommand(&session_, session_.segments(), after, "Rename a segment"));
}

void MainWindow::refreshSegmentsTable() {
  refreshingTable_ = true;
  const auto& segments = session_.segments();
  segmentTable_->setRowCount(static_cast<int>(segments.size()));
  for (int i = 0; i < static_cast<int>(segments.size()); ++i) {
    const auto& s = segments[i];
    auto cell = [&](int column, const QString& text, bool editable) {
      auto* item = new QTableWidgetItem(text);
      if (!editable) item->setFlags(item->flags() & ~Qt::ItemIsEditable);
      segmentTable_->setItem(i, column, item);
    };
    cell(0, QString::number(s.first), false);
    cell(1, QString::number(s.last), false);
    cell(
        2,
        QString("%1–%2").arg(s.first * frameTime(), 0, 'f', 2).arg(s.last * frameTime(), 0, 'f', 2),
        false);
    cell(3, QString::fromStdString(s.label), true);
  }
  refreshingTable_ = false;
}

namespace {
std::vector<segmentation::Segment> asSegments(const std::vector<SegmentEntry>& entries) {
  std::vector<segmentation::Segment> out;
  for (const auto& e : entries) out.push_back({e.first, e.last, 1});
  return out;
}
}  // namespace

bool MainWindow::exportSegmentsCsv(const QString& path) {
  try {
    core::io::writeFileAtomically(
        path.toStdString(),
        segmentation::formatSegmentsCsv(asSegments(session_.segments()), frameTime()));
    return true;
  } catch (const std::exception& e) {
    fail("Cannot export", QString::fromStdString(e.what()));
    return false;
  }
}

bool MainWindow::exportSegmentsJson(const QString& path) {
  try {
    const std::string file =
        session_.scene().characters.empty() ? "" : session_.scene().characters[0].file;
    core::io::writeFileAtomically(
        path.toStdString(),
        segmentation::formatSegmentsJson(asSegments(session_.segments()), frameTime(), file));
    return true;
  } catch (const std::exception& e) {
    fail("Cannot export", QString::fromStdString(e.what()));
    return false;
  }
}

bool MainWindow::exportClips(const QString& folder) {
  const Build* b = session_.build();
  if (!b) return false;
  try {
    fs::create_directories(folder.toStdString());
    const std::string stem = QFileInfo(QString::fromStdString(session_.scene().characters[0].file))
                                 .completeBaseName()
                                 .toStdString();
    for (std::size_t i = 0; i < session_.segments().size(); ++i) {
      const auto& s = session_.segments()[i];
      char name[48];
      std::snprintf(name, sizeof name, "_segment%02zu.bvh", i);
      core::io::writeBvh((fs::path(folder.toStdString()) / (stem + name)).string(),
                         b->primary.skeleton,
                         b->primary.motion.slice(s.first, s.last - s.first + 1));
    }
    statusBar()->showMessage(
        QString("Wrote %1 clips to %2").arg(session_.segments().size()).arg(folder), 4000);
    return true;
  } catch (const std::exception& e) {
    fail("Cannot export the clips", QString::fromStdString(e.what()));
    return false;
  }
}

QString MainWindow::compareWithLabels(const QString& labels, const QString& trial,
                                      double toleranceS) {
  try {
    int frames = 0;
    const std::vector<int> truth =
        segmentation::readTruthCuts(labels.toStdString(), trial.toStdString(), &frames);
    if (frames != frameCount() && session_.build() &&
        frames != session_.build()->primary.motion.frameCount())
      throw core::InputError(labels.toStdString(), 0,
                             "trial " + trial.toStdString() + " has " + std::to_string(frames) +
                                 " frames but the take has " +
                                 std::to_string(session_.build()->primary.motion.frameCount()));
    std::vector<int> cuts;
    for (std::size_t i = 0; i + 1 < session_.segments().size(); ++i)
      cuts.push_back(session_.segments()[i].last);
    const auto e = segmentation::evaluateCuts(
        truth, cuts, static_cast<int>(std::lround(toleranceS / frameTime())));
    const QString text =
        QString("Against %1 (±%2 s): precision %3, recall %4, F1 %5 (tp %6, fp %7, fn %8)")
            .arg(trial)
            .arg(toleranceS)
            .arg(e.precision, 0, 'f', 2)
            .arg(e.recall, 0, 'f', 2)
            .arg(e.f1, 0, 'f', 2)
            .arg(e.tp)
            .arg(e.fp)
            .arg(e.fn);
    evaluationLabel_->setText(text);
    return text;
  } catch (const std::exception& e) {
    fail("Cannot compare", QString::fromStdString(e.what()));
    return {};
  }
}

}  // namespace trajex::gui
