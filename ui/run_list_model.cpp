#include "ui/run_list_model.h"

#include <QFont>
#include <limits>

#include "control/controller_params.h"

namespace smc::ui {
namespace {

// Distinguishable on white, in order of use (Tableau 10).
const QColor kPalette[] = {QColor(31, 119, 180),  QColor(214, 39, 40),   QColor(44, 160, 44),
                           QColor(255, 127, 14),  QColor(148, 103, 189), QColor(140, 86, 75),
                           QColor(227, 119, 194), QColor(127, 127, 127), QColor(188, 189, 34),
                           QColor(23, 190, 207)};

}  // namespace

int RunListModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(runs_.size());
}
int RunListModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumnCount;
}

QVariant RunListModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const Run& r = *runs_[static_cast<std::size_t>(index.row())];
  if (role == Qt::FontRole && r.baseline) {  // the reference the others are compared with
    QFont bold;
    bold.setBold(true);
    return bold;
  }
  switch (index.column()) {
    case kName:
      if (role == Qt::DisplayRole || role == Qt::EditRole) return r.name;
      if (role == Qt::DecorationRole) return r.colour;
      if (role == Qt::CheckStateRole) return r.visible ? Qt::Checked : Qt::Unchecked;
      if (role == Qt::ToolTipRole) return tr("Check: visible. Double-click: rename.");
      break;
    case kController:
      if (role == Qt::DisplayRole) return QString::fromUtf8(control::controller_name(r.scenario.controller));
      break;
    case kCondition:
      if (role == Qt::DisplayRole) return condition_label(r.scenario);
      break;
    case kGains:
      if (role == Qt::DisplayRole) return key_gains_label(r.scenario);
      break;
    case kBaseline:
      if (role == Qt::CheckStateRole) return r.baseline ? Qt::Checked : Qt::Unchecked;
      if (role == Qt::ToolTipRole) return tr("Pinned as baseline: kept when a live run is replaced");
      break;
    case kState:
      if (role == Qt::DisplayRole) {
        if (!r.complete) return r.hardware ? tr("running on target") : tr("running");
        if (!r.end_reason.isEmpty()) return r.end_reason;
        if (r.end == model::RunOutcome::End::stopped) return tr("stopped");
        if (r.end == model::RunOutcome::End::diverged) return tr("diverged");
        return r.live ? (r.stale ? tr("live (stale: editor changed)") : tr("live")) : tr("done");
      }
      break;
    default:
      break;
  }
  return {};
}

bool RunListModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  if (!index.isValid()) return false;
  const int id = id_at(index.row());
  if (index.column() == kName && role == Qt::EditRole && !value.toString().trimmed().isEmpty()) {
    rename(id, value.toString().trimmed());
    return true;
  }
  if (index.column() == kName && role == Qt::CheckStateRole) {
    set_visible(id, value.toInt() == Qt::Checked);
    return true;
  }
  if (index.column() == kBaseline && role == Qt::CheckStateRole) {
    set_baseline(id, value.toInt() == Qt::Checked);
    return true;
  }
  return false;
}

QVariant RunListModel::headerData(int section, Qt::Orientation o, int role) const {
  if (o != Qt::Horizontal || role != Qt::DisplayRole) return {};
  static const char* names[] = {"Run", "Controller", "Condition", "Key gains", "Baseline", "State"};
  return tr(names[section]);
}

Qt::ItemFlags RunListModel::flags(const QModelIndex& index) const {
  Qt::ItemFlags f = Qt::ItemIsEnabled | Qt::ItemIsSelectable;
  if (index.column() == kName) f |= Qt::ItemIsEditable | Qt::ItemIsUserCheckable;
  if (index.column() == kBaseline) f |= Qt::ItemIsUserCheckable;
  return f;
}

int RunListModel::add(Run run) {
  run.id = next_id_++;
  if (!run.colour.isValid()) run.colour = free_colour();
  if (run.name.isEmpty())
    run.name = QStringLiteral("#%1 %2").arg(run.id).arg(
        QString::fromUtf8(control::controller_name(run.scenario.controller)));
  const int row = rowCount();
  beginInsertRows({}, row, row);
  runs_.push_back(std::make_unique<Run>(std::move(run)));
  endInsertRows();
  emit runAdded(runs_.back()->id);
  return runs_.back()->id;
}

QColor RunListModel::free_colour() const {
  // The palette colour the fewest current runs use (first in palette order on a tie): a new run never
  // takes the colour of one on screen while the palette has another, however many came and went.
  std::size_t best = 0;
  int best_uses = std::numeric_limits<int>::max();
  for (std::size_t k = 0; k < std::size(kPalette); ++k) {
    int uses = 0;
    for (const auto& r : runs_) uses += r->colour == kPalette[k] ? 1 : 0;
    if (uses < best_uses) {
      best = k;
      best_uses = uses;
    }
  }
  return kPalette[best];
}

void RunListModel::remove(int id) {
  const int row = row_of(id);
  if (row < 0) return;
  emit runAboutToBeRemoved(id);
  beginRemoveRows({}, row, row);
  runs_.erase(runs_.begin() + row);
  endRemoveRows();
}

void RunListModel::clear() {
  while (!runs_.empty()) remove(runs_.back()->id);
}

Run* RunListModel::find(int id) {
  const int row = row_of(id);
  return row < 0 ? nullptr : runs_[static_cast<std::size_t>(row)].get();
}
const Run* RunListModel::find(int id) const {
  const int row = row_of(id);
  return row < 0 ? nullptr : runs_[static_cast<std::size_t>(row)].get();
}

int RunListModel::id_at(int row) const {
  return row >= 0 && row < rowCount() ? runs_[static_cast<std::size_t>(row)]->id : -1;
}

int RunListModel::row_of(int id) const {
  for (std::size_t k = 0; k < runs_.size(); ++k)
    if (runs_[k]->id == id) return static_cast<int>(k);
  return -1;
}

void RunListModel::changed_row(int id) {
  const int row = row_of(id);
  if (row < 0) return;
  emit dataChanged(index(row, 0), index(row, kColumnCount - 1));
  emit runChanged(id);
}

void RunListModel::set_visible(int id, bool visible) {
  if (Run* r = find(id); r && r->visible != visible) {
    r->visible = visible;
    changed_row(id);
  }
}
void RunListModel::set_baseline(int id, bool baseline) {
  if (Run* r = find(id); r && r->baseline != baseline) {
    r->baseline = baseline;
    if (baseline) r->live = false;  // a pinned run is no longer replaced by auto re-run
    changed_row(id);
  }
}
void RunListModel::rename(int id, const QString& name) {
  if (Run* r = find(id)) {
    r->name = name;
    changed_row(id);
  }
}
void RunListModel::set_stale(int id, bool stale) {
  if (Run* r = find(id); r && r->stale != stale) {
    r->stale = stale;
    changed_row(id);
  }
}
void RunListModel::mark_complete(int id) {
  if (Run* r = find(id)) {
    r->complete = true;
    changed_row(id);
  }
}

}  // namespace smc::ui
