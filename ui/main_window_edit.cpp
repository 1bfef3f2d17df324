// MainWindow: the Edit menu - undo / redo (QUndoStack) of committed editor changes and of Clear,
// so a destructive action needs no modal confirmation: the status bar says what went and how to get
// it back. Also "Save scenario" (the editor's scenario as a scenario file).
#include <QMenu>
#include <QMenuBar>
#include <QStatusBar>
#include <QUndoCommand>
#include <QUndoStack>
#include <functional>

#include "model/scenario_io.h"
#include "ui/exporter.h"
#include "ui/main_window.h"
#include "ui/metrics_table.h"
#include "ui/scenario_panel.h"

namespace smc::ui {
namespace {

// An editor change: before -> after (both complete, committed scenarios).
class EditCommand : public QUndoCommand {
 public:
  EditCommand(std::function<void(const model::Scenario&)> apply, model::Scenario before,
              model::Scenario after, const QString& text)
      : QUndoCommand(text), apply_(std::move(apply)), before_(std::move(before)), after_(std::move(after)) {}
  void undo() override { apply_(before_); }
  void redo() override {
    if (first_)
      first_ = false;  // already applied by the user's edit
    else
      apply_(after_);
  }

 private:
  std::function<void(const model::Scenario&)> apply_;
  model::Scenario before_, after_;
  bool first_ = true;
};

// Clear: the runs taken out of the list, put back by undo (as new rows, same names and colours).
class ClearCommand : public QUndoCommand {
 public:
  ClearCommand(RunListModel& runs, std::vector<int> ids, std::function<void()> refresh)
      : QUndoCommand(QObject::tr("Clear %1 runs").arg(ids.size())),
        runs_(runs),
        ids_(std::move(ids)),
        refresh_(std::move(refresh)) {}
  void redo() override {
    taken_.clear();
    for (int id : ids_)
      if (auto r = runs_.take(id)) taken_.push_back(std::move(*r));
    refresh_();
  }
  void undo() override {
    ids_.clear();
    for (auto& r : taken_) ids_.push_back(runs_.add(std::move(r)));
    taken_.clear();
    refresh_();
  }

 private:
  RunListModel& runs_;
  std::vector<int> ids_;
  std::vector<Run> taken_;
  std::function<void()> refresh_;
};

}  // namespace

void MainWindow::build_edit_menu() {
  undo_ = new QUndoStack(this);
  QAction* undo = undo_->createUndoAction(this, tr("&Undo"));
  undo->setShortcut(QKeySequence::Undo);
  undo->setObjectName("undoAction");
  QAction* redo = undo_->createRedoAction(this, tr("&Redo"));
  redo->setShortcut(QKeySequence::Redo);
  auto* edit = new QMenu(tr("&Edit"), this);
  edit->addActions({undo, redo});
  // After File: the usual place.
  const auto menus = menuBar()->actions();
  menuBar()->insertMenu(menus.size() > 1 ? menus[1] : nullptr, edit);
}

void MainWindow::record_edit() {
  const model::Scenario now = panel_->scenario();
  if (applying_undo_ || !undo_) {
    last_committed_ = now;
    return;
  }
  if (model::scenario_to_json(now) == model::scenario_to_json(last_committed_)) return;
  auto apply = [this](const model::Scenario& s) {
    applying_undo_ = true;
    panel_->setScenario(s);  // commits: auto re-run follows, record_edit only remembers it
    applying_undo_ = false;
  };
  undo_->push(new EditCommand(apply, last_committed_, now, tr("Edit scenario")));
  last_committed_ = now;
}

void MainWindow::clear_runs() {
  std::vector<int> ids;
  for (const auto& r : runs_.runs())
    if (!r->baseline) ids.push_back(r->id);
  sims_->drop_queued();
  // The run in progress is stopped and dropped, not kept for undo: its data would be partial.
  const int current = sims_->current();
  if (const Run* r = runs_.find(current); r && !r->complete && !r->baseline) {
    runs_.remove(current);
    std::erase(ids, current);
  }
  if (ids.empty()) return update_actions();
  undo_->push(new ClearCommand(runs_, ids, [this] {
    metrics_->refresh(runs_);
    update_actions();
  }));
  statusBar()->showMessage(tr("Removed %1 runs - Edit > Undo (Ctrl+Z) brings them back").arg(ids.size()),
                           10000);
}

QString MainWindow::save_scenario_file(const QString& path) {
  if (!panel_->valid()) return tr("the scenario is invalid: %1").arg(panel_->errors().join("; "));
  return write_file_atomic(path, QByteArray::fromStdString(model::scenario_to_json(panel_->scenario())));
}

}  // namespace smc::ui
