#pragma once

// The Segments panel: a segmentation method run on the first take (on a worker thread), the
// segments listed (click to jump, edit a label to rename), merged, split and deleted, exported
// as CSV, JSON or clips, and scored against a label file.

#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QTableWidget;

namespace trajex::gui {

class Document;

class SegmentsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SegmentsPanel(Document& document, QWidget* parent = nullptr);

  // Scores the segments against `labels` and shows the result here; empty on failure.
  QString compare(const QString& labels, const QString& trial, double toleranceS);

 private:
  void refresh();

  Document& document_;
  QComboBox* method_;
  QDoubleSpinBox* minLength_;
  QDoubleSpinBox* threshold_;
  QCheckBox* joinTransitions_;
  QTableWidget* table_;
  QLabel* evaluation_;
  bool refreshing_ = false;
};

}  // namespace trajex::gui
