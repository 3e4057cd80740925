#include "joint_tree.h"

#include "document.h"

namespace trajex::gui {

JointTree::JointTree(Document& document, QWidget* parent)
    : QTreeWidget(parent), document_(document) {
  setHeaderLabels({"Joint"});
  connect(this, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem* item) {
    if (item) document_.selectJoint(item->text(0));
  });
  connect(&document_.session(), &Session::built, this, &JointTree::onBuilt);
  connect(&document_, &Document::selectedJointChanged, this, &JointTree::showSelected);
}

void JointTree::onBuilt() {
  const Build* b = document_.build();
  if (!b || b->characters.empty()) return;
  const QString file = QString::fromStdString(document_.scene().characters[0].file);
  if (topLevelItemCount() > 0 && skeletonFile_ == file) return;
  const core::Skeleton& s = b->characters[0].take.skeleton;
  blockSignals(true);
  clear();
  std::vector<QTreeWidgetItem*> items(s.jointCount());
  for (int j = 0; j < s.jointCount(); ++j) {
    items[j] =
        s.parent(j) < 0 ? new QTreeWidgetItem(this) : new QTreeWidgetItem(items[s.parent(j)]);
    items[j]->setText(0, QString::fromStdString(s.name(j)));
  }
  expandAll();
  skeletonFile_ = file;
  blockSignals(false);
}

void JointTree::showSelected() {
  const auto found = findItems(document_.selectedJoint(), Qt::MatchExactly | Qt::MatchRecursive);
  if (found.isEmpty() || currentItem() == found.front()) return;
  blockSignals(true);
  setCurrentItem(found.front());
  blockSignals(false);
}

}  // namespace trajex::gui
