#pragma once

// A combo box of the names in a choice table (core/choices.h): each item's text and data is the
// name, its tooltip the row's help, so a filter or method added to a table appears here too.

#include <QComboBox>
#include <QString>

#include "trajex/core/choices.h"

namespace trajex::gui {

template <class E>
void addChoices(QComboBox* box) {
  for (const auto& row : core::choiceRows<E>()) {
    const QString name =
        QString::fromUtf8(row.name.data(), static_cast<qsizetype>(row.name.size()));
    box->addItem(name, name);
    box->setItemData(box->count() - 1,
                     QString::fromUtf8(row.help.data(), static_cast<qsizetype>(row.help.size())),
                     Qt::ToolTipRole);
  }
}

}  // namespace trajex::gui
