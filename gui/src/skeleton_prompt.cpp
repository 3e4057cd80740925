#include "skeleton_prompt.h"

#include <QFileDialog>
#include <QFileInfo>

#include "trajex/core/io/reader.h"

namespace trajex::gui {

std::optional<std::string> skeletonFor(const QString& take, QWidget* parent) {
  const QFileInfo info(take);
  // Not an AMC, or no such file (the reader says so, with the path): nothing to ask.
  if (info.suffix().compare("amc", Qt::CaseInsensitive) != 0 || !info.isFile())
    return std::string();
  QString why;
  try {
    core::io::findSkeletonFor(take.toStdString());
    return std::string();
  } catch (const std::exception&) {
    // None or several beside it: the reader's message names the command line's flag, so the
    // dialog says it in its own words.
    QStringList found = info.dir().entryList({"*.asf", "*.ASF"}, QDir::Files);
    why = found.isEmpty() ? QString("no .asf file beside it")
                          : QString("%1 .asf files beside it").arg(found.size());
  }
  QFileDialog dialog(parent,
                     QString("Choose the skeleton (ASF) of %1 — %2").arg(info.fileName(), why),
                     info.absolutePath(), "ASF skeletons (*.asf *.ASF);;All files (*)");
  dialog.setFileMode(QFileDialog::ExistingFile);
  dialog.setObjectName("skeletonDialog");
  if (dialog.exec() != QDialog::Accepted || dialog.selectedFiles().isEmpty()) return std::nullopt;
  return dialog.selectedFiles().front().toStdString();
}

}  // namespace trajex::gui
