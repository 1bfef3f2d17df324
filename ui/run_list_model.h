#pragma once
// The runs of the session as a table model: colour + name (editable: rename; check box: visible),
// controller, load condition, key gains, baseline (check box: pinned), state. Owns the Run records.
#include <QAbstractTableModel>
#include <memory>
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

 signals:
  void runAdded(int id);
  void runAboutToBeRemoved(int id);
  void runChanged(int id);  ///< name, visibility, baseline or state

 private:
  int row_of(int id) const;
  void changed_row(int id);
  std::vector<std::unique_ptr<Run>> runs_;
  QColor free_colour() const;
  int next_id_ = 1;
};

}  // namespace smc::ui
