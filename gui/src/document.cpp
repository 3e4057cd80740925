#include "document.h"

#include <QFileInfo>
#include <QSettings>
#include <QUndoStack>
#include <filesystem>

#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/io/take_writer.h"
#include "trajex/ops/load.h"
#include "trajex/segmentation/segments_io.h"
#include "ui_steps.h"
#include "undo_commands.h"

namespace trajex::gui {

namespace fs = std::filesystem;

Document::Document(QObject* parent)
    : QObject(parent), undo_(new QUndoStack(this)), steps_(new UiSteps(this)) {
  const QSettings settings;
  units_.length = settings.value("units/length").toString() == "m" ? LengthDisplay::Metres
                                                                   : LengthDisplay::Centimetres;
  units_.sigma = settings.value("units/sigma").toString() == "frames" ? SigmaDisplay::Frames
                                                                      : SigmaDisplay::Seconds;
  // Before any view follows the build (connected first): the joint they show and a frame
  // inside the take.
  connect(&session_, &Session::built, this, [this] {
    const Build* b = session_.build();
    if (!b || b->characters.empty()) return;
    const core::Skeleton& s = b->characters[0].take.skeleton;
    if (selectedJoint_.isEmpty() || !s.find(selectedJoint_.toStdString()))
      selectedJoint_ = QString::fromStdString(edits::defaultJoint(s));
    frame_ = std::clamp(frame_, 0, std::max(0, frameCount() - 1));
  });
  // A score is about the cuts it scored: a rename keeps it, any other change drops it.
  connect(&session_, &Session::segmentsChanged, this, [this] {
    if (labelScore_.isEmpty() || edits::cutsOf(session_.segments()) == scoredCuts_) return;
    labelScore_.clear();
    emit labelsChanged();
  });
}

bool Document::busy() const {
  return session_.busy() || !steps_->idle();
}

Document::~Document() {
  session_.cancel();
  session_.waitForBuild();
}

void Document::start(const scene::Scene& scene, const QString& scenePath) {
  undo_->clear();
  session_.startDocument();
  session_.setScenePath(scenePath);
  session_.setSegments({});
  session_.setCue({});
  frame_ = 0;
  labelCuts_.clear();
  labelScore_.clear();
  scoredCuts_.clear();
  emit labelsChanged();
  session_.setScene(scene);
  emit started();
}

int Document::frameCount() const {
  const Build* b = session_.build();
  int n = 0;
  if (b)
    for (const auto& c : b->characters) n = std::max(n, c.positions.frameCount());
  return n;
}

double Document::frameTime() const {
  const Build* b = session_.build();
  return b && !b->characters.empty() ? b->characters[0].take.motion.frameTime() : 1.0 / 120;
}

void Document::setFrame(int frame) {
  const int n = frameCount();
  frame_ = n > 0 ? std::clamp(frame, 0, n - 1) : 0;
  emit frameChanged(frame_);
}

void Document::selectJoint(const QString& name) {
  if (name.isEmpty() || name == selectedJoint_) return;
  const Build* b = session_.build();
  if (b && !b->characters.empty() && !b->characters[0].take.skeleton.find(name.toStdString()))
    return;  // the first character has no such joint
  selectedJoint_ = name;
  emit selectedJointChanged(name);
}

void Document::setResponseSigmaS(double sigma) {
  if (sigma == responseSigmaS_) return;
  responseSigmaS_ = sigma;
  emit responseSigmaChanged(sigma);
}

void Document::setShowTrajectories(bool on) {
  showTrajectories_ = on;
  emit viewOptionsChanged();
}

void Document::setShowOriginal(bool on) {
  showOriginal_ = on;
  emit viewOptionsChanged();
}

void Document::setShowBodies(bool on) {
  showBodies_ = on;
  emit viewOptionsChanged();
}

void Document::setExaggerateSurface(bool on) {
  exaggerateSurface_ = on;
  emit viewOptionsChanged();
}

void Document::pushScene(const std::optional<scene::Scene>& after, const QString& text) {
  if (!after) return;
  session_.setPreviewFrame(frame_);
  undo_->push(new SceneCommand(&session_, session_.scene(), *after, text));
}

void Document::pushSegments(const std::optional<edits::Segments>& after, const QString& text) {
  if (after) undo_->push(new SegmentsCommand(&session_, session_.segments(), *after, text));
}

void Document::setUnits(const DisplayUnits& units) {
  if (units == units_) return;
  units_ = units;
  QSettings settings;
  settings.setValue("units/length", units_.lengthName());
  settings.setValue("units/sigma", units_.sigmaName());
  emit unitsChanged();
}

double Document::metresPerUnit() const {
  const Build* b = session_.build();
  return b ? b->primary.skeleton.lengthUnit().metresPerUnit : 1;
}

void Document::setExaggeration(const QString& mode, double sigmaS, double amount, bool keepFeet) {
  const auto after =
      edits::withExaggeration(session_.scene(), mode.toStdString(), sigmaS, amount, keepFeet);
  if (!after) return;
  setResponseSigmaS(sigmaS);  // the response plot shows the filter's width
  pushScene(after, QString("Exaggerate (%1, σ %2 s)").arg(mode).arg(sigmaS));
}

void Document::removeExaggeration() {
  pushScene(edits::withoutExaggeration(session_.scene()), "Remove the exaggeration");
}

void Document::setStretch(const QStringList& joints, int first, int last, double factor,
                          const edits::EndPointOptions& options) {
  std::vector<std::string> names;
  for (const QString& j : joints) names.push_back(j.toStdString());
  pushScene(
      edits::withStretch(session_.scene(), names, first, last, factor, options),
      QString("Stretch %1 ×%2 over %3:%4").arg(joints.join(",")).arg(factor).arg(first).arg(last));
}

void Document::setTargets(const edits::Targets& targets, int first, int last,
                          const edits::EndPointOptions& options) {
  pushScene(edits::withTargets(session_.scene(), targets, first, last, options), "Move end points");
}

void Document::moveEndPoints(const std::vector<edits::Handle>& handles,
                             const edits::EndPointOptions& options) {
  if (session_.scene().characters.empty() || !session_.scene().characters[0].exaggerate) return;
  const auto& first = session_.scene().characters[0];
  const auto& e = *first.exaggerate;
  setTargets(edits::targetsOf(first, handles), e.first, e.last, options);
}

void Document::addChild(double age, const QString& method) {
  pushScene(edits::withChild(session_.scene(), age, method.toStdString(), metresPerUnit()),
            QString("Add a %1-year-old (%2)").arg(age).arg(method));
}

bool Document::addTake(const QString& path, const std::string& skeleton) {
  try {
    core::io::ReadOptions options;
    options.skeletonPath = skeleton;
    options.decoding = core::Decoding::ChannelsOnly;  // checked here, decoded by the build
    core::io::readTake(path.toStdString(), options);
  } catch (const std::exception& e) {
    emit failed("Cannot add " + QFileInfo(path).fileName(), QString::fromStdString(e.what()));
    return false;
  }
  pushScene(
      edits::withTake(session_.scene(), QFileInfo(path).absoluteFilePath().toStdString(), skeleton,
                      QFileInfo(path).completeBaseName().toStdString(), metresPerUnit()),
      "Add " + QFileInfo(path).fileName());
  return true;
}

void Document::placeCharacter(int index, double dx, double dz, double headingDeg,
                              double timeOffsetS) {
  const auto after = edits::withPlacement(session_.scene(), index, dx, dz, headingDeg, timeOffsetS);
  if (after)
    pushScene(after,
              QString("Place %1").arg(QString::fromStdString(after->characters[index].name)));
}

void Document::removeCharacter(int index) {
  const auto after = edits::withoutCharacter(session_.scene(), index);
  if (after)
    pushScene(
        after,
        QString("Remove %1").arg(QString::fromStdString(session_.scene().characters[index].name)));
}

void Document::runSegmentation(const QString& method, double minLengthS, double threshold,
                               bool joinTransitions) {
  auto build = session_.sharedBuild();
  if (!build) return;
  struct Outcome {
    std::optional<edits::Segmentation> result;
    QString error;
  };
  const std::string m = method.toStdString();
  session_.run<Outcome>(
      [build, m, minLengthS, threshold, joinTransitions] {
        try {
          return Outcome{edits::segmentPrimary(*build, m, minLengthS, threshold, joinTransitions),
                         {}};
        } catch (const std::exception& e) {
          return Outcome{std::nullopt, QString::fromStdString(e.what())};
        }
      },
      [this, method](Outcome o) {
        if (!o.result) {
          emit failed("Cannot segment", o.error);
          return;
        }
        const auto count = o.result->segments.size();
        session_.setCue(std::move(o.result->cue));
        undo_->push(
            new SegmentsCommand(&session_, session_.segments(), std::move(o.result->segments),
                                QString("Segment (%1): %2 segments").arg(method).arg(count)));
      });
}

void Document::mergeSegmentWithNext(int index) {
  pushSegments(edits::mergedWithNext(session_.segments(), index), "Merge segments");
}

void Document::splitSegmentAt(int frame) {
  pushSegments(edits::splitAt(session_.segments(), frame), QString("Split at frame %1").arg(frame));
}

void Document::deleteSegment(int index) {
  pushSegments(edits::withoutSegment(session_.segments(), index), "Delete a segment");
}

void Document::renameSegment(int index, const QString& label) {
  pushSegments(edits::renamed(session_.segments(), index, label.toStdString()), "Rename a segment");
}

bool Document::exportSegmentsCsv(const QString& path) {
  try {
    core::io::writeFileAtomically(
        path.toStdString(),
        segmentation::formatSegmentsCsv(edits::asSegments(session_.segments()), frameTime()));
    return true;
  } catch (const std::exception& e) {
    emit failed("Cannot export", QString::fromStdString(e.what()));
    return false;
  }
}

bool Document::exportSegmentsJson(const QString& path) {
  try {
    const std::string file =
        session_.scene().characters.empty() ? "" : session_.scene().characters[0].file;
    core::io::writeFileAtomically(
        path.toStdString(), segmentation::formatSegmentsJson(edits::asSegments(session_.segments()),
                                                             frameTime(), file));
    return true;
  } catch (const std::exception& e) {
    emit failed("Cannot export", QString::fromStdString(e.what()));
    return false;
  }
}

bool Document::exportClips(const QString& folder) {
  const Build* b = wholeBuild();
  if (!b) return false;
  try {
    fs::create_directories(folder.toStdString());
    const std::string stem = QFileInfo(QString::fromStdString(session_.scene().characters[0].file))
                                 .completeBaseName()
                                 .toStdString();
    for (std::size_t i = 0; i < session_.segments().size(); ++i) {
      const auto& s = session_.segments()[i];
      core::io::writeBvh(
          (fs::path(folder.toStdString()) / edits::clipFileName(stem, i, s.label)).string(),
          b->primary.skeleton, b->primary.motion.slice(s.first, s.last - s.first + 1));
    }
    emit message(QString("Wrote %1 clips to %2").arg(session_.segments().size()).arg(folder));
    return true;
  } catch (const std::exception& e) {
    emit failed("Cannot export the clips", QString::fromStdString(e.what()));
    return false;
  }
}

void Document::checkExport(const QString& path, core::io::OutputKind kind) const {
  std::vector<std::string> inputs;
  for (const auto& c : session_.scene().characters) {
    inputs.push_back(c.file);
    inputs.push_back(c.skeleton);
  }
  inputs.push_back(session_.scenePath().toStdString());
  ops::checkOutputs({{path.toStdString(), kind, path.toStdString()}}, inputs);
}

const Build* Document::wholeBuild() {
  // A preview's characters are solved around one frame only: a file gets the whole take.
  if (session_.build() && session_.build()->preview) session_.waitForBuild();
  return session_.build();
}

bool Document::exportTake(int character, const QString& path, core::OutputUnits units) {
  const Build* b = wholeBuild();
  try {
    if (!b || character < 0 || character >= static_cast<int>(b->characters.size()))
      throw core::InputError(path.toStdString(), 0, "no such character to export");
    checkExport(path);
    const auto& c = b->characters[character];
    // A glTF file is in metres whatever `units` says (its writer converts).
    core::io::writeTake(path.toStdString(), c.take.skeleton, c.take.motion,
                        core::lengthScale(units, c.take.skeleton.lengthUnit()));
    emit message("Wrote " + path);
    return true;
  } catch (const std::exception& e) {
    emit failed("Cannot export", QString::fromStdString(e.what()));
    return false;
  }
}

bool Document::exportScene(const QString& path) {
  const Build* b = wholeBuild();
  try {
    if (!b || b->characters.empty())
      throw core::InputError(path.toStdString(), 0, "no characters to export");
    if (!core::io::holdsSeveralTakes(path.toStdString()))
      throw core::InputError(path.toStdString(), 0,
                             "a scene is exported as glTF: give the file a .glb or .gltf name");
    checkExport(path);
    std::vector<core::io::GltfCharacter> characters;
    for (const BuiltCharacter& c : b->characters)
      characters.push_back({c.name, &c.take.skeleton, &c.take.motion});
    const QString scene = session_.scenePath();
    const std::string name =
        QFileInfo(scene.isEmpty() ? path : scene).completeBaseName().toStdString();
    core::io::writeTakes(path.toStdString(), characters, name);
    emit message(QString("Wrote %1 (%2 characters)").arg(path).arg(characters.size()));
    return true;
  } catch (const std::exception& e) {
    emit failed("Cannot export", QString::fromStdString(e.what()));
    return false;
  }
}

bool Document::saveScene(const QString& path) {
  try {
    for (const auto& c : session_.scene().characters)
      if (fs::exists(path.toStdString()) && fs::equivalent(path.toStdString(), c.file))
        throw core::InputError(path.toStdString(), 0, "refusing to overwrite an input file");
    scene::writeScene(session_.scene(), path.toStdString());
    session_.setScenePath(path);
    undo_->setClean();
    emit message("Saved " + path);
    return true;
  } catch (const std::exception& e) {
    emit failed("Cannot save the scene", QString::fromStdString(e.what()));
    return false;
  }
}

QString Document::compareWithLabels(const QString& labels, const QString& trial,
                                    double toleranceS) {
  try {
    const Build* b = session_.build();
    const int sceneFrames = frameCount();
    std::vector<int> truth;
    const auto e = edits::evaluateAgainstLabels(
        session_.segments(), labels.toStdString(), trial.toStdString(), toleranceS,
        b ? b->primary.motion.frameCount() : sceneFrames, sceneFrames, frameTime(), &truth);
    labelCuts_ = std::move(truth);
    scoredCuts_ = edits::cutsOf(session_.segments());
    labelScore_ =
        QString("Against %1 (±%2 s): precision %3, recall %4, F1 %5 (tp %6, fp %7, fn %8)")
            .arg(trial)
            .arg(toleranceS)
            .arg(e.precision, 0, 'f', 2)
            .arg(e.recall, 0, 'f', 2)
            .arg(e.f1, 0, 'f', 2)
            .arg(e.tp)
            .arg(e.fp)
            .arg(e.fn);
    emit labelsChanged();
    return labelScore_;
  } catch (const std::exception& e) {
    emit failed("Cannot compare", QString::fromStdString(e.what()));
    return {};
  }
}

}  // namespace trajex::gui
