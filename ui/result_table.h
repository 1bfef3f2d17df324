#pragma once
// The side panel of the analysis views (Spectrum, Frequency response): a read-only table with one
// row per run, the run's name in its plot colour, and a note below it for what could not be shown.
// One place for it, so the views look and behave alike.

#include <QColor>
#include <QString>

class QLabel;
class QTableWidget;
class QTableWidgetItem;
class QVBoxLayout;
class QWidget;

namespace smc::ui {

struct ResultSide {
  QVBoxLayout* layout;  // the table (stretching) above the note; the caller adds it to its body
  QTableWidget* table;
  QLabel* note;
};

// `table_name` and `note_name` are the widgets' object names (the tests find them by name).
ResultSide make_result_side(QWidget* parent, const char* table_name, const char* note_name, int columns);

// A new row whose first cell is the run's name in its colour, with `tip` as its tooltip; returns the row.
int add_run_row(QTableWidget* table, const QString& name, const QColor& colour, const QString& tip);

}  // namespace smc::ui
