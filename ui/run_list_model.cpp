#include "ui/run_list_model.h"

#include <QFont>
#include <limits>

#include "control/controller_params.h"
#include "model/scenario_io.h"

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
      if (role == Qt::DisplayRole) {
        if (r.baseline && !baseline_for(r.id)) return tr("(baseline)");
        const QString c = changes(r.id);
        return c.isEmpty() ? tr("none") : c;
      }
      if (role == Qt::ToolTipRole) {
        const Run* b = baseline_for(r.id);
        return tr("Compared with %1.\nGains: %2")
            .arg(b ? tr("the baseline %1").arg(b->name) : tr("the paper's values for this controller"),
                 key_gains_label(r.scenario));
      }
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
        const QString state =
            r.live ? (r.stale ? tr("live (stale: editor changed)") : tr("live")) : tr("done");
        const Run* same = duplicate_of(r.id);
        return same ? tr("%1 (same as %2)").arg(state, same->name) : state;
      }
      if (role == Qt::ToolTipRole && duplicate_of(r.id))
        return tr("Its scenario is identical to that of %1: the same run twice")
            .arg(duplicate_of(r.id)->name);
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
  static const char* names[] = {"Run", "Controller", "Condition", "Changes", "Baseline", "State"};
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
    run.name = QStringLiteral("#%1 %2")
                   .arg(next_number_++)
                   .arg(QString::fromUtf8(control::controller_name(run.scenario.controller)));
  {
    model::Scenario recipe = run.scenario;
    recipe.name.clear();
    recipes_[run.id] = model::scenario_to_json(recipe);
  }
  const int row = rowCount();
  beginInsertRows({}, row, row);
  runs_.push_back(std::make_unique<Run>(std::move(run)));
  endInsertRows();
  const int id = runs_.back()->id;
  emit runAdded(id);
  comparison_changed();
  return id;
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
  take(id);
}

std::optional<Run> RunListModel::take(int id) {
  const int row = row_of(id);
  if (row < 0) return std::nullopt;
  emit runAboutToBeRemoved(id);
  beginRemoveRows({}, row, row);
  Run out = std::move(*runs_[static_cast<std::size_t>(row)]);
  runs_.erase(runs_.begin() + row);
  recipes_.erase(id);
  endRemoveRows();
  comparison_changed();
  return out;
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
    comparison_changed();
  }
}
void RunListModel::rename(int id, const QString& name) {
  if (Run* r = find(id)) {
    r->name = name;
    changed_row(id);
    comparison_changed();  // "same as <name>" in the others' state
  }
}
const Run* RunListModel::baseline_for(int id) const {
  for (const auto& r : runs_)
    if (r->baseline && r->id != id) return r.get();
  return nullptr;
}

namespace {
model::Scenario reference_for(const Run& r, const Run* baseline) {
  if (baseline) return baseline->scenario;
  return model::paper_scenario(r.scenario.controller, model::load_condition(r.scenario.load));
}
}  // namespace

QString RunListModel::changes(int id) const {
  const Run* r = find(id);
  return r ? differences(r->scenario, reference_for(*r, baseline_for(id))) : QString();
}

const Run* RunListModel::duplicate_of(int id) const {
  const auto it = recipes_.find(id);
  if (it == recipes_.end()) return nullptr;
  for (const auto& r : runs_) {
    if (r->id == id) return nullptr;  // only earlier runs
    if (auto o = recipes_.find(r->id); o != recipes_.end() && o->second == it->second) return r.get();
  }
  return nullptr;
}

QString RunListModel::legend_name(int id) const {
  const Run* r = find(id);
  if (!r) return {};
  const Run* b = baseline_for(id);
  if (r->baseline && !b) return r->name;
  const QString v = difference_values(r->scenario, reference_for(*r, b));
  return v.isEmpty() ? r->name : r->name + "  " + v;
}

void RunListModel::comparison_changed() {
  if (runs_.empty()) return;
  emit dataChanged(index(0, kGains), index(rowCount() - 1, kState));
  emit comparisonChanged();
}

void RunListModel::set_stale(int id, bool stale) {
  if (Run* r = find(id); r && r->stale != stale) {
    r->stale = stale;
    // The State cell only: not runChanged(), which redraws plots and rebuilds the metrics table
    // (this runs on every keystroke of an edit).
    const int row = row_of(id);
    emit dataChanged(index(row, kState), index(row, kState));
  }
}
void RunListModel::mark_complete(int id) {
  if (Run* r = find(id)) {
    r->complete = true;
    changed_row(id);
  }
}

}  // namespace smc::ui
