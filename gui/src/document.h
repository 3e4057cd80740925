#pragma once

// The document the panels work on: the session (scene, builds, segments), its undo history and
// what every view shares — the frame shown, the selected joint, the σ the response plot uses,
// what the 3D view draws. No widgets: panels call the edits here and follow the signals; the
// edits compute their result with the Qt-free functions of scene_edits.h and push it as one
// undo command.

#include <QObject>
#include <QString>
#include <QStringList>

#include "display_units.h"
#include "scene_edits.h"
#include "session.h"
#include "trajex/core/io/formats.h"
#include "trajex/core/output_units.h"

class QUndoStack;

namespace trajex::gui {

class UiSteps;
// The keys of the UI thread's steps after an edit (UiSteps::post).
// UiStepPlotWarmUp + plot for each plot.
enum UiStep { UiStepScene, UiStepPlots, UiStepWarmUp, UiStepPlotWarmUp };

class Document : public QObject {
  Q_OBJECT
 public:
  explicit Document(QObject* parent = nullptr);
  ~Document() override;

  Session& session() { return session_; }
  const Session& session() const { return session_; }
  QUndoStack& undoStack() { return *undo_; }
  // Where the views queue what they remake after an edit, one step per turn of the event loop.
  UiSteps& steps() { return *steps_; }
  // Something is being built, filtered or remade for the views.
  bool busy() const;
  const scene::Scene& scene() const { return session_.scene(); }
  const Build* build() const { return session_.build(); }

  // A new document: `scene`, an empty undo history, no segments, the first frame.
  void start(const scene::Scene& scene, const QString& scenePath);

  // Frames of the built scene (its longest character) and the first character's frame time.
  int frameCount() const;
  double frameTime() const;
  int frame() const { return frame_; }
  void setFrame(int frame);  // clamped to the take
  QString selectedJoint() const { return selectedJoint_; }
  void selectJoint(const QString& name);
  double responseSigmaS() const { return responseSigmaS_; }
  void setResponseSigmaS(double sigma);
  bool showTrajectories() const { return showTrajectories_; }
  void setShowTrajectories(bool on);
  bool showOriginal() const { return showOriginal_; }
  void setShowOriginal(bool on);
  // Bodies around the characters (trajex::body), skinned to their joints.
  bool showBodies() const { return showBodies_; }
  void setShowBodies(bool on);
  // The Exaggerate panel's "Body surface": with bodies shown, the first character's filter
  // squashes and stretches its body (core/surface_filter.h) and its skeleton moves as captured.
  bool exaggerateSurface() const { return exaggerateSurface_; }
  void setExaggerateSurface(bool on);
  // Lengths in m or cm, σ in s or frames (remembered in the settings).
  const DisplayUnits& units() const { return units_; }
  void setUnits(const DisplayUnits& units);
  // Metres per length unit of the first take (1 before one is built).
  double metresPerUnit() const;

  // Edits; each is one undo step, or nothing when it changes nothing.
  void setExaggeration(const QString& mode, double sigmaS, double amount, bool keepFeet);
  void removeExaggeration();
  void setStretch(const QStringList& joints, int first, int last, double factor,
                  const edits::EndPointOptions& options);
  void setTargets(const edits::Targets& targets, int first, int last,
                  const edits::EndPointOptions& options);
  // The end-point handles dropped where they are now: they become absolute targets.
  void moveEndPoints(const std::vector<edits::Handle>& handles,
                     const edits::EndPointOptions& options);
  void addChild(double age, const QString& method);
  // `skeleton`: the ASF of an AMC take, empty to find it beside the take.
  bool addTake(const QString& path, const std::string& skeleton = {});
  void placeCharacter(int index, double dx, double dz, double headingDeg, double timeOffsetS);
  void removeCharacter(int index);
  // Segments the first take on a worker thread; the result is one undo step when it arrives.
  // joinTransitions: a sit-down, stand-up or settling into a pose joins the activity it leads
  // into (segmentation/transitions.h).
  void runSegmentation(const QString& method, double minLengthS, double threshold,
                       bool joinTransitions = true);
  void mergeSegmentWithNext(int index);
  void splitSegmentAt(int frame);
  void deleteSegment(int index);
  void renameSegment(int index, const QString& label);

  // Files; each reports failure through failed() and returns false.
  bool exportSegmentsCsv(const QString& path);
  bool exportSegmentsJson(const QString& path);
  bool exportClips(const QString& folder);
  // One character as BVH or glTF, by the path's extension (the take writers of formats.h); a
  // BVH with its lengths in `units` (the take's own, metres, centimetres), a glTF in metres.
  bool exportTake(int character, const QString& path,
                  core::OutputUnits units = core::OutputUnits::File);
  // Every character in one glTF file (.glb or .gltf), each its own skinned figure.
  bool exportScene(const QString& path);
  bool saveScene(const QString& path);
  // ops::checkOutputs for an export of `kind` (a take, an image, a video): a writer's extension
  // for it, and none of the scene's files. Throws core::InputError.
  void checkExport(const QString& path,
                   core::io::OutputKind kind = core::io::OutputKind::Take) const;
  // The score as one line, or empty after failed(). The label file's cuts stay drawn (plots,
  // timeline) until another take is opened or another label file compared; the score line
  // stays while the segments keep the cuts it scored (a rename keeps it, a new run, merge or
  // split clears it).
  QString compareWithLabels(const QString& labels, const QString& trial, double toleranceS);
  const std::vector<int>& labelCuts() const { return labelCuts_; }  // frames before each cut
  QString labelScore() const { return labelScore_; }

 signals:
  void started();  // a new document
  void frameChanged(int frame);
  void selectedJointChanged(const QString& name);
  void responseSigmaChanged(double sigmaS);
  void viewOptionsChanged();
  void failed(const QString& title, const QString& message);
  void message(const QString& text);  // for the status bar
  void labelsChanged();               // labelCuts() or labelScore()
  void unitsChanged();

 private:
  // The build shown, after waiting for the whole one when a preview is shown.
  const Build* wholeBuild();
  void pushScene(const std::optional<scene::Scene>& after, const QString& text);
  void pushSegments(const std::optional<edits::Segments>& after, const QString& text);

  Session session_;
  QUndoStack* undo_;
  UiSteps* steps_;
  int frame_ = 0;
  QString selectedJoint_;
  double responseSigmaS_ = 0.1;
  bool showTrajectories_ = true;
  bool showOriginal_ = true;
  bool showBodies_ = false;
  bool exaggerateSurface_ = false;
  DisplayUnits units_;
  std::vector<int> labelCuts_;
  QString labelScore_;
  std::vector<int> scoredCuts_;  // the segments' cuts labelScore_ is about
};

}  // namespace trajex::gui
