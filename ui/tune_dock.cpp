#include "ui/tune_dock.h"

#include <qcustomplot.h>
#include <QComboBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <fstream>

#include "model/scenario_io.h"
#include "model/scenario_keys.h"
#include "ui/presets.h"
#include "ui/scenario_panel.h"

namespace smc::ui {

namespace {

using nlohmann::json;

enum Column { kKeyCol, kMinCol, kMaxCol, kScaleCol };

QString number(const json& v) {
  return v.is_number() ? QString::fromStdString(v.dump()) : QString();
}

json number_or_text(const QString& t) {
  const auto j = json::parse(t.trimmed().toStdString(), nullptr, false);
  return j.is_discarded() || !j.is_number() ? json(t.trimmed().toStdString()) : j;
}

}  // namespace

TuneDock::TuneDock(ScenarioPanel* editor, QWidget* parent) : QWidget(parent), editor_(editor) {
  setObjectName("tuneDockWidget");
  auto* top = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  top->addLayout(form);
  preset_ = new QComboBox(this);
  preset_->setObjectName("tunePreset");
  for (const auto& p : list_tune_presets()) {
    preset_->addItem(p.name, p.path);
    preset_->setItemData(preset_->count() - 1, p.description, Qt::ToolTipRole);
  }
  form->addRow(tr("Preset"), preset_);
  auto* base = new QHBoxLayout;
  base_label_ = new QLabel(tr("the preset's"), this);
  base_label_->setObjectName("tuneBase");
  base_label_->setWordWrap(true);
  base_clear_ = new QPushButton(tr("Use the preset's"), this);
  base_clear_->setObjectName("tuneBaseClear");
  base_clear_->setEnabled(false);
  base->addWidget(base_label_, 1);
  base->addWidget(base_clear_);
  form->addRow(tr("Base scenario"), base);
  budget_ = new QSpinBox(this);
  budget_->setRange(1, 1'000'000);
  budget_->setValue(3000);
  budget_->setToolTip(tr("optimizer.max_evaluations: the CMA-ES budget of cost evaluations"));
  form->addRow(tr("Evaluations"), budget_);
  gains_ = new QTableWidget(0, 4, this);
  gains_->setObjectName("tuneGains");
  gains_->setHorizontalHeaderLabels({tr("Gain"), tr("Min"), tr("Max"), tr("Scale")});
  gains_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  gains_->verticalHeader()->setVisible(false);
  gains_->setMinimumHeight(100);
  top->addWidget(gains_);

  auto* buttons = new QHBoxLayout;
  run_ = new QPushButton(tr("Tune"), this);
  run_->setObjectName("tuneRun");
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setObjectName("tuneCancel");
  apply_ = new QPushButton(tr("Apply to the gain editor"), this);
  apply_->setObjectName("tuneApply");
  buttons->addWidget(run_);
  buttons->addWidget(cancel_);
  buttons->addWidget(apply_);
  top->addLayout(buttons);
  status_ = new QLabel(this);
  status_->setObjectName("tuneStatus");
  top->addWidget(status_);
  best_ = new QLabel(this);
  best_->setObjectName("tuneBest");
  best_->setWordWrap(true);
  best_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  top->addWidget(best_);
  message_ = new QLabel(this);
  message_->setObjectName("tuneMessage");
  message_->setWordWrap(true);
  top->addWidget(message_);
  plot_ = new QCustomPlot(this);
  plot_->setObjectName("tunePlot");
  plot_->setMinimumHeight(200);
  plot_->addGraph();
  plot_->graph(0)->setName(tr("best cost"));
  plot_->graph(0)->setLineStyle(QCPGraph::lsStepLeft);
  plot_->graph(0)->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, 4));
  plot_->xAxis->setLabel(tr("evaluations"));
  plot_->yAxis->setLabel(tr("best cost so far"));
  plot_->yAxis->setScaleType(QCPAxis::stLogarithmic);
  plot_->yAxis->setTicker(QSharedPointer<QCPAxisTickerLog>::create());
  top->addWidget(plot_, 1);

  connect(preset_, &QComboBox::currentIndexChanged, this, &TuneDock::on_preset_changed);
  connect(base_clear_, &QPushButton::clicked, this, &TuneDock::clear_base_scenario);
  connect(run_, &QPushButton::clicked, this, &TuneDock::run);
  connect(cancel_, &QPushButton::clicked, this, &TuneDock::cancel);
  connect(apply_, &QPushButton::clicked, this, [this] {
    const QString e = apply_best();
    set_message(e.isEmpty() ? tr("gains applied to the editor") : e, !e.isEmpty());
  });
  connect(&runner_, &TuneRunner::progressed, this, &TuneDock::on_progress);
  connect(&runner_, &TuneRunner::finished, this, &TuneDock::on_finished);
  on_preset_changed();
  update_buttons();
}

void TuneDock::on_preset_changed() {
  const QString path = preset_->currentData().toString();
  if (path.isEmpty()) return;
  std::ifstream f(path.toStdString());
  const auto doc = json::parse(f, nullptr, false);
  if (!doc.is_object()) {
    set_message(tr("%1 is not a JSON object").arg(path), true);
    return;
  }
  set_spec_document(doc, QFileInfo(path).absolutePath());
  set_message(QString::fromStdString(doc.value("description", std::string())), false);
}

bool TuneDock::select_preset(const QString& name) {
  const int i = preset_->findText(name);
  if (i < 0) return false;
  preset_->setCurrentIndex(i);
  on_preset_changed();  // also when it was already the current one
  return true;
}

void TuneDock::set_spec_document(const json& doc, const QString& base_dir) {
  doc_ = doc;
  base_dir_ = base_dir;
  gains_->setRowCount(0);
  if (doc.contains("gains") && doc["gains"].is_array())
    for (const auto& g : doc["gains"]) {
      if (!g.is_object()) continue;
      const int r = gains_->rowCount();
      gains_->insertRow(r);
      auto* key = new QTableWidgetItem(QString::fromStdString(g.value("key", std::string())));
      key->setFlags(key->flags() & ~Qt::ItemIsEditable);
      gains_->setItem(r, kKeyCol, key);
      gains_->setItem(r, kMinCol, new QTableWidgetItem(number(g.value("min", json()))));
      gains_->setItem(r, kMaxCol, new QTableWidgetItem(number(g.value("max", json()))));
      gains_->setItem(r, kScaleCol,
                      new QTableWidgetItem(QString::fromStdString(g.value("scale", std::string("log")))));
    }
  if (doc.contains("optimizer") && doc["optimizer"].contains("max_evaluations") &&
      doc["optimizer"]["max_evaluations"].is_number())
    budget_->setValue(doc["optimizer"]["max_evaluations"].get<int>());
}

json TuneDock::spec_document() const {
  json doc = doc_;
  if (doc.contains("gains") && doc["gains"].is_array())
    for (int r = 0; r < gains_->rowCount() && r < static_cast<int>(doc["gains"].size()); ++r) {
      auto& g = doc["gains"][static_cast<std::size_t>(r)];
      g["min"] = number_or_text(gains_->item(r, kMinCol)->text());
      g["max"] = number_or_text(gains_->item(r, kMaxCol)->text());
      g["scale"] = gains_->item(r, kScaleCol)->text().trimmed().toStdString();
    }
  doc["optimizer"]["max_evaluations"] = budget_->value();
  if (!base_override_.is_null()) doc["scenario"] = base_override_;
  return doc;
}

void TuneDock::set_base_scenario(const model::Scenario& s, const QString& label) {
  base_override_ = model::scenario_to_json_value(s);
  base_label_->setText(label);
  base_clear_->setEnabled(true);
}

void TuneDock::clear_base_scenario() {
  base_override_ = json();
  base_label_->setText(tr("the preset's"));
  base_clear_->setEnabled(false);
}

std::variant<model::TuneSpec, std::string> TuneDock::build_spec() const {
  if (doc_.is_null()) return std::string("no tuning preset (resources/tunes) was found");
  return model::tune_spec_from_json(spec_document().dump(), base_dir_.toStdString());
}

bool TuneDock::run() {
  if (runner_.running()) return false;
  auto spec = build_spec();
  if (const auto* e = std::get_if<std::string>(&spec)) {
    set_message(QString::fromStdString(*e), true);
    return false;
  }
  plot_->graph(0)->data()->clear();
  plot_->replot();
  best_->clear();
  set_message(tr("tuning..."), false);
  runner_.start(std::move(std::get<model::TuneSpec>(spec)), jobs_);
  update_buttons();
  return true;
}

std::vector<double> TuneDock::best_gains() const {
  if (runner_.result()) return runner_.result()->best_gains;
  return runner_.progress().empty() ? std::vector<double>{} : runner_.progress().back().best_gains;
}

void TuneDock::on_progress() {
  const auto& steps = runner_.progress();
  auto* g = plot_->graph(0);
  g->data()->clear();
  for (const auto& s : steps)
    if (s.best_cost > 0 && std::isfinite(s.best_cost))
      g->addData(static_cast<double>(s.evaluations), s.best_cost);
  plot_->rescaleAxes();
  plot_->replot();
  const auto& last = steps.back();
  status_->setText(tr("%1: %2 evaluations, best cost %3")
                       .arg(QString::fromStdString(last.phase))
                       .arg(last.evaluations)
                       .arg(last.best_cost, 0, 'g', 6));
  const auto* spec = runner_.spec();
  QStringList parts;
  for (std::size_t i = 0; i < last.best_gains.size() && i < spec->gains.size(); ++i)
    parts << QString("%1 = %2").arg(spec->gains[i].key()).arg(last.best_gains[i], 0, 'g', 6);
  best_->setText(tr("best gains: ") + parts.join(", "));
}

void TuneDock::on_finished() {
  update_buttons();
  const auto& r = runner_.result();
  if (!r) return;
  if (!runner_.progress().empty()) on_progress();
  set_message(tr("%1 after %2 evaluations (%3 s): cost %4, the scenario's own gains %5")
                  .arg(r->cancelled ? tr("cancelled") : tr("done"))
                  .arg(static_cast<qlonglong>(r->history.size()))
                  .arg(r->wall_s, 0, 'f', 1)
                  .arg(r->best_cost, 0, 'g', 6)
                  .arg(r->reference.cost, 0, 'g', 6),
              false);
}

QString TuneDock::apply_best() {
  const auto* spec = runner_.spec();
  const auto gains = best_gains();
  if (!spec || gains.size() != spec->gains.size()) return tr("no tuned gains yet");
  model::Scenario s = editor_->scenario();
  s.controller = spec->base.controller;
  for (std::size_t i = 0; i < gains.size(); ++i) {
    const auto key = model::resolve_scenario_key(std::string("gains.") + spec->gains[i].key());
    if (const auto* e = std::get_if<std::string>(&key)) return QString::fromStdString(*e);
    if (auto e = model::set_scenario_value(s, std::get<model::ScenarioKey>(key), gains[i]))
      return QString::fromStdString(*e);
  }
  editor_->setScenario(s);
  return editor_->valid() ? QString() : editor_->errors().join("; ");
}

void TuneDock::set_message(const QString& text, bool error) {
  message_->setText(text);
  message_->setStyleSheet(error ? "color: #b00000;" : "");
}

void TuneDock::update_buttons() {
  run_->setEnabled(!runner_.running());
  cancel_->setEnabled(runner_.running());
}

}  // namespace smc::ui
