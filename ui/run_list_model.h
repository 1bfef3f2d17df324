#pragma once
// The runs of the session as a table model: colour + name (editable: rename; check box: visible),
// controller, load condition, changes (what differs from the pinned baseline, or from the paper's
// values when none is pinned; tooltip: every gain), baseline (check box: pinned), state (flags a
// run whose scenario duplicates an earlier one's). Owns the Run records. Automatic names number
// runs in the order they are made ("#3 hosm"); a name given to add() uses no number.
#include <QAbstractTableModel>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ui/run.h"

namespace smc::ui {

class RunListModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column { kName, kController, kCondition, kGains, kBaseline, kState, kColumnCount };
  using QAbstractTableModel::QAbstractTableModel;

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role) override;
  QVariant headerData(int section, Qt::Orientation o, int role) const override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;

  /// Takes the run, gives it an id and (if it has none) the least used colour; returns the id.
  int add(Run run);
  void remove(int id);
  /// Removes the run and hands it back (for undo); nullopt if there is no such run.
  std::optional<Run> take(int id);
  void clear();
  Run* find(int id);
  const Run* find(int id) const;
  const std::vector<std::unique_ptr<Run>>& runs() const { return runs_; }
  int id_at(int row) const;
  void set_visible(int id, bool visible);
  void set_baseline(int id, bool baseline);
  void rename(int id, const QString& name);
  void set_stale(int id, bool stale);
  void mark_complete(int id);  ///< after the run's samples and metrics are filled in
  /// The run `id` is compared with: the first pinned baseline other than itself, else null.
  const Run* baseline_for(int id) const;
  /// What differs from the baseline (or the paper's values), e.g. "W 8 -> 12". "" when nothing does.
  QString changes(int id) const;
  /// The earlier run with the same scenario (name aside), else null.
  const Run* duplicate_of(int id) const;
  /// For the plots' legends: the name and the values that differ, e.g. "#3 hosm W=12".
  QString legend_name(int id) const;

 signals:
  void runAdded(int id);
  void runAboutToBeRemoved(int id);
  void runChanged(int id);   ///< name, visibility, baseline or state
  void comparisonChanged();  ///< a run or a baseline came or went: changes and legend names move

 private:
  int row_of(int id) const;
  void changed_row(int id);
  std::vector<std::unique_ptr<Run>> runs_;
  QColor free_colour() const;
  void comparison_changed();            ///< the Changes and State columns of every row
  std::map<int, std::string> recipes_;  ///< id -> scenario JSON without its name (duplicates)
  int next_id_ = 1;
  int next_number_ = 1;
};

}  // namespace smc::ui
