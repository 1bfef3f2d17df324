#include "ui/result_table.h"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

namespace smc::ui {

ResultSide make_result_side(QWidget* parent, const char* table_name, const char* note_name, int columns) {
  auto* side = new QVBoxLayout;
  auto* table = new QTableWidget(0, columns, parent);
  table->setObjectName(table_name);
  table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table->verticalHeader()->hide();
  table->horizontalHeader()->setStretchLastSection(true);
  side->addWidget(table, 1);
  auto* note = new QLabel(parent);
  note->setObjectName(note_name);
  note->setWordWrap(true);
  side->addWidget(note);
  return {side, table, note};
}

int add_run_row(QTableWidget* table, const QString& name, const QColor& colour, const QString& tip) {
  const int row = table->rowCount();
  table->insertRow(row);
  auto* item = new QTableWidgetItem(name);
  item->setForeground(colour);
  item->setToolTip(tip);
  table->setItem(row, 0, item);
  return row;
}

}  // namespace smc::ui
