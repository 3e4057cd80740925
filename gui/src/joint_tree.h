#pragma once

// The joint tree of the first character; the current item is the document's selected joint.

#include <QTreeWidget>

namespace trajex::gui {

class Document;

class JointTree : public QTreeWidget {
  Q_OBJECT
 public:
  explicit JointTree(Document& document, QWidget* parent = nullptr);

 private:
  void onBuilt();
  void showSelected();

  Document& document_;
  QString skeletonFile_;  // whose joints are listed
};

}  // namespace trajex::gui
