#pragma once

// Every edit of a session is one of these on the window's QUndoStack: the scene before and
// after (characters, their placement, the exaggeration), or the segments before and after.

#include <QUndoCommand>

#include "session.h"

namespace trajex::gui {

// A part of the session's state before and after an edit; undo and redo hand one to `Apply`.
template <typename State, auto Apply>
class StateCommand : public QUndoCommand {
 public:
  StateCommand(Session* session, State before, State after, const QString& text)
      : QUndoCommand(text),
        session_(session),
        before_(std::move(before)),
        after_(std::move(after)) {}
  void redo() override { (session_->*Apply)(after_); }
  void undo() override { (session_->*Apply)(before_); }

 private:
  Session* session_;
  State before_, after_;
};

using SceneCommand = StateCommand<scene::Scene, &Session::setScene>;
using SegmentsCommand = StateCommand<std::vector<SegmentEntry>, &Session::setSegments>;

}  // namespace trajex::gui
