#include "ui/cursors.h"

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>

#include "ui/run_list_model.h"

namespace smc::ui {

std::size_t sample_index_at(const std::vector<model::Sample>& samples, double t_s) {
  const auto it = std::upper_bound(samples.begin(), samples.end(), t_s,
                                   [](double t, const model::Sample& s) { return t < s.t_s; });
  return it == samples.begin() ? 0 : static_cast<std::size_t>(it - samples.begin()) - 1;
}

std::vector<CursorRow> cursor_rows(const RunListModel& runs, const std::vector<TraceDef>& traces, double t_a,
                                   double t_b) {
  std::vector<CursorRow> rows;
  for (const auto& r : runs.runs()) {
    if (!r->visible || r->samples.empty()) continue;
    const auto& sa = r->samples[sample_index_at(r->samples, t_a)];
    const auto& sb = r->samples[sample_index_at(r->samples, t_b)];
    for (const auto& t : traces)
      rows.push_back({r->name, t.label, sa.t_s, sb.t_s, sa.*t.field, sb.*t.field, sb.*t.field - sa.*t.field});
  }
  return rows;
}

CursorPanel::CursorPanel(const RunListModel& runs, std::vector<TraceDef> traces, QWidget* parent)
    : QWidget(parent), runs_(runs), traces_(std::move(traces)) {
  auto* lay = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  table_ = new QTableWidget(0, 5, this);
  table_->setObjectName("cursorTable");
  // Short headers and 4-digit cells (full precision in the tooltip): all five columns fit the dock.
  table_->setHorizontalHeaderLabels({tr("Run"), tr("Trace"), tr("A"), tr("B"), tr("B - A")});
  table_->horizontalHeader()->setStretchLastSection(false);  // a stretched one is at least 100 px
  table_->horizontalHeader()->setMinimumSectionSize(36);
  table_->verticalHeader()->hide();
  table_->setTextElideMode(Qt::ElideMiddle);
  QFont small = table_->font();  // a point smaller: A, B and B - A of 4 digits fit a 330 px dock
  small.setPointSizeF(std::max(6.0, small.pointSizeF() - 1.0));
  table_->setFont(small);
  table_->verticalHeader()->setDefaultSectionSize(QFontMetrics(small).height() + 4);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  delta_ = new QLabel(this);  // before the spin boxes: setting their values refreshes it
  delta_->setObjectName("cursorDelta");
  a_ = new QDoubleSpinBox(this);
  b_ = new QDoubleSpinBox(this);
  for (auto* s : {a_, b_}) {
    s->setDecimals(5);
    s->setRange(-1e4, 1e4);
    s->setSingleStep(1e-3);
    s->setSuffix(" s");
    s->setKeyboardTracking(false);
    connect(s, &QDoubleSpinBox::valueChanged, this, [this] {
      refresh();
      emit cursorsChanged(t_a(), t_b());
    });
  }
  a_->setObjectName("cursorA");
  b_->setObjectName("cursorB");
  a_->setValue(0.325);
  b_->setValue(0.65);
  form->addRow(tr("Cursor A (Ctrl+click)"), a_);
  form->addRow(tr("Cursor B (Shift+click)"), b_);
  form->addRow(delta_);
  lay->addLayout(form);
  lay->addWidget(table_);
}

double CursorPanel::t_a() const {
  return a_->value();
}
double CursorPanel::t_b() const {
  return b_->value();
}

void CursorPanel::set_cursor(int which, double t) {
  (which == 0 ? a_ : b_)->setValue(t);
}

void CursorPanel::set_display_units(const DisplayUnits& units) {
  units_ = units;
  sized_rows_ = static_cast<std::size_t>(-1);  // the texts' widths change: resize the columns
  refresh();
}

void CursorPanel::refresh() {
  const double dt = t_b() - t_a();
  delta_->setText(
      dt == 0.0
          ? tr("\u0394t = B - A = 0 s")
          : tr("\u0394t = B - A = %1 s, 1/\u0394t = %2 Hz").arg(dt, 0, 'g', 4).arg(1.0 / dt, 0, 'g', 4));
  const auto rows = cursor_rows(runs_, traces_, t_a(), t_b());
  table_->setRowCount(static_cast<int>(rows.size()));
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    const auto& r = rows[static_cast<std::size_t>(i)];
    const double k = units_.label_factor(r.trace);
    const double values[] = {k * r.a, k * r.b, k * r.delta};
    const QString cells[] = {r.run, units_.label(r.trace), QString::number(values[0], 'g', 4),
                             QString::number(values[1], 'g', 4), QString::number(values[2], 'g', 4)};
    for (int c = 0; c < 5; ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      if (c < 2) item->setToolTip(cells[c]);
      if (c >= 2) {
        const double v = values[c - 2];
        item->setData(Qt::UserRole, v);
        item->setToolTip(QString::number(v, 'g', 17));
      }
      table_->setItem(i, c, item);
    }
  }
  // Measuring every cell costs: only when rows are added (a live re-run removes a run's rows and
  // adds them back; fewer rows fit the columns already).
  if (rows.size() > sized_rows_ || rows.empty()) {
    sized_rows_ = rows.size();
    table_->resizeColumnsToContents();
    fit_columns();
  }
}

void CursorPanel::fit_columns() {
  // The values (A, B, B - A) keep their width; the run and trace names give up what the dock
  // lacks, down to 40 px each (elided, the whole name in the tooltip): no sideways scrolling.
  int total = 0;
  for (int c = 0; c < table_->columnCount(); ++c) total += table_->columnWidth(c);
  int excess = total - table_->viewport()->width();
  for (int c : {0, 1}) {
    if (excess <= 0) break;
    const int cut = std::min(excess, std::max(0, table_->columnWidth(c) - 40));
    table_->setColumnWidth(c, table_->columnWidth(c) - cut);
    excess -= cut;
  }
}

void CursorPanel::resizeEvent(QResizeEvent* e) {
  QWidget::resizeEvent(e);
  table_->resizeColumnsToContents();
  fit_columns();
}

}  // namespace smc::ui
