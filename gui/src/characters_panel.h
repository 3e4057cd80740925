#pragma once

// The Characters panel: the scene's characters (with what was done to each), a child of the
// first take or another take added, one removed, and one placed (offset, heading, time
// offset). It edits the document and lists what the last build made.

#include <QWidget>

class QComboBox;
class QDoubleSpinBox;
class QListWidget;

namespace trajex::gui {

class Document;

class CharactersPanel : public QWidget {
  Q_OBJECT
 public:
  explicit CharactersPanel(Document& document, QWidget* parent = nullptr);

  int currentCharacter() const;

 private:
  void refresh();
  void showPlacement(int row);
  // One unit of character `row`'s offsets, as shown.
  double lengthScale(int row) const;

  Document& document_;
  QListWidget* list_;
  QDoubleSpinBox* age_;
  QComboBox* method_;
  QDoubleSpinBox* offsetX_;
  QDoubleSpinBox* offsetZ_;
  QDoubleSpinBox* heading_;
  QDoubleSpinBox* timeOffset_;
};

}  // namespace trajex::gui
