#include "ui/metrics_table.h"

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QFont>
#include <QHeaderView>
#include <QKeyEvent>
#include <cmath>
#include <optional>

#include "model/metrics.h"
#include "ui/run_list_model.h"

namespace smc::ui {
namespace {

// NaN (a metric that does not apply, e.g. the step metrics of a cos1 run) shows as a dash and sorts
// after every number (a strict weak order for the sort).
class NumberItem : public QTableWidgetItem {
 public:
  explicit NumberItem(double v)
      : QTableWidgetItem(std::isnan(v) ? QStringLiteral("\u2013") : QString::number(v, 'g', 4)) {
    setData(Qt::UserRole, v);
    setToolTip(std::isnan(v) ? QObject::tr("not applicable or not reached") : QString::number(v, 'g', 17));
  }
  bool operator<(const QTableWidgetItem& o) const override {
    const double a = data(Qt::UserRole).toDouble(), b = o.data(Qt::UserRole).toDouble();
    if (std::isnan(a) || std::isnan(b)) return !std::isnan(a) && std::isnan(b);
    return a < b;
  }
};

}  // namespace

MetricsTable::MetricsTable(QWidget* parent) : QTableWidget(parent) {
  setObjectName("metricsTable");
  setColumnCount(1 + static_cast<int>(std::size(model::kMetricFields)));
  set_headers();
  setEditTriggers(NoEditTriggers);
  setSortingEnabled(true);
  verticalHeader()->hide();
  verticalHeader()->setDefaultSectionSize(fontMetrics().height() + 6);
  setWordWrap(false);
  setContextMenuPolicy(Qt::ActionsContextMenu);
  difference_action_ = new QAction(tr("Difference from baseline"), this);
  difference_action_->setCheckable(true);
  difference_action_->setToolTip(tr("Each run's metrics as the difference from its pinned baseline"));
  connect(difference_action_, &QAction::toggled, this, &MetricsTable::set_difference_mode);
  addAction(difference_action_);
  auto* copy_action = new QAction(tr("Copy"), this);
  connect(copy_action, &QAction::triggered, this, &MetricsTable::copy);
  addAction(copy_action);
}

void MetricsTable::set_difference_mode(bool on) {
  if (difference_ == on) return;
  difference_ = on;
  difference_action_->setChecked(on);
  if (runs_) refresh(*runs_);
}

void MetricsTable::set_headers() {
  QStringList headers{tr("Run")};
  for (const auto& f : model::kMetricFields)
    headers << QStringLiteral("%1\n[%2]").arg(QString::fromUtf8(f.label),
                                              units_.unit(QString::fromUtf8(f.unit)));
  setHorizontalHeaderLabels(headers);
  for (int c = 1; c < columnCount(); ++c)
    horizontalHeaderItem(c)->setToolTip(QString::fromUtf8(model::kMetricFields[c - 1].key));
}

void MetricsTable::set_display_units(const DisplayUnits& units) {
  units_ = units;
  set_headers();
}

void MetricsTable::refresh(const RunListModel& runs) {
  runs_ = &runs;
  setSortingEnabled(false);
  setRowCount(0);
  for (const auto& r : runs.runs()) {
    if (!r->visible || !r->complete) continue;
    const int row = rowCount();
    insertRow(row);
    auto* name = new QTableWidgetItem(r->name);
    name->setForeground(r->colour);
    if (r->end != model::RunOutcome::End::completed || !r->end_reason.isEmpty()) {
      // Metrics over part of a run do not compare with those of complete runs: say so.
      const double t_end = r->samples.empty() ? 0.0 : r->samples.back().t_s;
      name->setText(tr("%1 [partial: %2 at %3 s of %4 s]")
                        .arg(r->name, r->end == model::RunOutcome::End::diverged ? tr("diverged")
                                      : r->end_reason.isEmpty()                  ? tr("stopped")
                                                                                 : r->end_reason)
                        .arg(t_end, 0, 'g', 4)
                        .arg(r->scenario.sim.duration_s, 0, 'g', 4));
      name->setData(Qt::UserRole + 1, r->name);
      QFont italic = name->font();
      italic.setItalic(true);
      name->setFont(italic);
      name->setToolTip(tr("This run did not complete: its metrics cover only the part that ran"));
    }
    setItem(row, 0, name);
    const Run* base = difference_ ? runs.baseline_for(r->id) : nullptr;
    for (int c = 0; c < static_cast<int>(std::size(model::kMetricFields)); ++c) {
      const auto& f = model::kMetricFields[c];
      const double k = units_.factor(QString::fromUtf8(f.unit));
      const double v = k * (r->metrics.*(f.field));
      auto* cell = new NumberItem(v);
      if (base) {  // the value stays the item's data (sorting, copy); the text is the difference
        const double b = k * (base->metrics.*(f.field));
        QString text = QString::number(v - b, 'g', 3);
        if (v - b > 0) text.prepend('+');
        if (b != 0.0)
          text += QStringLiteral(" (%1%2 %)")
                      .arg(v >= b ? "+" : "")
                      .arg(100.0 * (v - b) / std::abs(b), 0, 'f', 0);
        cell->setText(text);
        cell->setToolTip(tr("%1; baseline %2 (%3)").arg(v, 0, 'g', 17).arg(b, 0, 'g', 17).arg(base->name));
      }
      setItem(row, c + 1, cell);
    }
  }
  setSortingEnabled(true);
  resizeColumnsToContents();
}

std::optional<double> MetricsTable::value(const QString& run, int field) const {
  for (int row = 0; row < rowCount(); ++row)
    if (item(row, 0) &&
        (item(row, 0)->text() == run || item(row, 0)->data(Qt::UserRole + 1).toString() == run))
      return item(row, field + 1)->data(Qt::UserRole).toDouble();
  return std::nullopt;
}

QString MetricsTable::to_tsv() const {
  const auto ranges = selectedRanges();
  auto selected = [&](int row, int col) {
    if (ranges.isEmpty()) return true;
    for (const auto& r : ranges)
      if (row >= r.topRow() && row <= r.bottomRow() && col >= r.leftColumn() && col <= r.rightColumn())
        return true;
    return false;
  };
  QStringList lines;
  QStringList head;
  for (int c = 0; c < columnCount(); ++c) head << horizontalHeaderItem(c)->text().replace('\n', ' ');
  lines << head.join('\t');
  for (int row = 0; row < rowCount(); ++row) {
    QStringList cells;
    bool any = false;
    for (int c = 0; c < columnCount(); ++c) {
      const bool s = selected(row, c);
      any = any || s;
      const auto* it = item(row, c);
      cells << (!it      ? QString()
                : c == 0 ? it->text()
                         : QString::number(it->data(Qt::UserRole).toDouble(), 'g', 17));
    }
    if (any) lines << cells.join('\t');
  }
  return lines.join('\n') + '\n';
}

void MetricsTable::copy() const {
  QApplication::clipboard()->setText(to_tsv());
}

void MetricsTable::keyPressEvent(QKeyEvent* e) {
  if (e->matches(QKeySequence::Copy)) {
    copy();
    return;
  }
  QTableWidget::keyPressEvent(e);
}

}  // namespace smc::ui
