#include "ui/sweep_dock.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>
#include <fstream>

#include "io/file.h"
#include "model/scenario_io.h"
#include "ui/presets.h"
#include "ui/sweep_plots.h"

namespace smc::ui {

namespace {

using nlohmann::json;

enum Column { kKeyCol, kKindCol, kSettingsCol, kRelativeCol };

// "from=0.1 to=1 count=10" -> {"from": 0.1, "to": 1, "count": 10}; "values=1,2,eq7" -> a list. A value
// that is not a JSON number stays text (an enumeration's name, or a typo the spec reader then names).
json parse_settings(const QString& text) {
  json out = json::object();
  auto value_of = [](const QString& v) {
    const auto j = json::parse(v.trimmed().toStdString(), nullptr, false);
    return j.is_discarded() || !j.is_number() ? json(v.trimmed().toStdString()) : j;
  };
  for (const QString& part : text.split(QRegularExpression("[\\s;]+"), Qt::SkipEmptyParts)) {
    const auto eq = part.indexOf('=');
    const QString name = eq < 0 ? part : part.left(eq);
    const QString value = eq < 0 ? QString() : part.mid(eq + 1);
    if (name == "values") {
      json list = json::array();
      for (const QString& v : value.split(',', Qt::SkipEmptyParts)) list.push_back(value_of(v));
      out[name.toStdString()] = list;
    } else {
      out[name.toStdString()] = value_of(value);
    }
  }
  return out;
}

QString format_settings(const json& axis) {
  QStringList parts;
  // The spec's order of fields (a JSON object's own order is alphabetical here).
  static const char* const order[] = {"values", "from", "to", "count", "mean", "sd", "min", "max"};
  json rest = axis;
  std::vector<std::pair<std::string, json>> fields;
  for (const char* f : order)
    if (rest.contains(f)) {
      fields.emplace_back(f, rest[f]);
      rest.erase(f);
    }
  for (const auto& [name, v] : rest.items()) fields.emplace_back(name, v);
  for (const auto& [name, v] : fields) {
    if (name == "key" || name == "kind" || name == "relative") continue;
    if (v.is_array()) {
      QStringList items;
      for (const auto& e : v)
        items << QString::fromStdString(e.is_string() ? e.get<std::string>() : e.dump());
      parts << QString::fromStdString(name) + "=" + items.join(',');
    } else {
      parts << QString::fromStdString(name) + "=" +
                   QString::fromStdString(v.is_string() ? v.get<std::string>() : v.dump());
    }
  }
  return parts.join(' ');
}

// The settings a new axis of this kind starts with, around value v (1 for a relative axis).
QString default_settings(model::AxisKind kind, double v, bool integer) {
  const double lo = v > 0 ? v / 2 : (v < 0 ? 2 * v : 0), hi = v > 0 ? 2 * v : (v < 0 ? v / 2 : 1);
  auto n = [](double x) { return QString::number(x, 'g', 6); };
  switch (kind) {
    case model::AxisKind::values:
      return "values=" + n(v);
    case model::AxisKind::linear:
      return QString("from=%1 to=%2 count=5").arg(n(lo), n(hi));
    case model::AxisKind::log:
      return QString("from=%1 to=%2 count=5").arg(n(v > 0 ? lo : 0.1), n(v > 0 ? hi : 10));
    case model::AxisKind::uniform:
    case model::AxisKind::log_uniform:
    case model::AxisKind::lhs:
      return QString("min=%1 max=%2").arg(n(lo), n(hi));
    case model::AxisKind::normal:
      return QString("mean=%1 sd=%2").arg(n(v), n(integer ? 1 : std::abs(v) * 0.1));
    case model::AxisKind::truncated_normal:
      return QString("mean=%1 sd=%2 min=%3 max=%4").arg(n(v), n(std::abs(v) * 0.1), n(lo), n(hi));
  }
  return {};
}

QComboBox* key_box(QWidget* parent) {
  auto* b = new QComboBox(parent);
  for (const auto& k : model::all_scenario_keys()) {
    b->addItem(QString::fromStdString(k.path()));
    b->setItemData(b->count() - 1, QString("%1 [%2]: %3").arg(k.spec->symbol, k.spec->unit, k.spec->help),
                   Qt::ToolTipRole);
  }
  return b;
}

}  // namespace

SweepDock::SweepDock(std::function<model::Scenario()> editor_scenario, QWidget* parent)
    : QWidget(parent), editor_scenario_(std::move(editor_scenario)) {
  setObjectName("sweepDockWidget");
  // The definition (scrolled when the dock is short) over the results, split by a handle.
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 0, 0, 0);
  auto* split = new QSplitter(Qt::Vertical, this);
  outer->addWidget(split);
  auto* definition = new QWidget;
  auto* top = new QVBoxLayout(definition);
  auto* scroll = new QScrollArea;
  scroll->setWidget(definition);
  scroll->setWidgetResizable(true);
  split->addWidget(scroll);
  auto* form = new QFormLayout;
  top->addLayout(form);

  preset_ = new QComboBox(this);
  preset_->setObjectName("sweepPreset");
  preset_->addItem(tr("(custom)"));
  for (const auto& p : list_sweep_presets()) {
    preset_->addItem(p.name, p.path);
    preset_->setItemData(preset_->count() - 1, p.description, Qt::ToolTipRole);
  }
  form->addRow(tr("Preset"), preset_);
  editor_base_ = new QCheckBox(tr("the editor's scenario"), this);
  editor_base_->setObjectName("sweepEditorBase");
  editor_base_->setChecked(true);
  editor_base_->setToolTip(tr("Unchecked: the preset's own base scenario"));
  form->addRow(tr("Base"), editor_base_);

  controllers_ = new QListWidget(this);
  controllers_->setObjectName("sweepControllers");
  controllers_->setFlow(QListView::LeftToRight);
  controllers_->setWrapping(true);
  controllers_->setMaximumHeight(56);
  for (const auto k : control::kAllControllerKinds) {
    auto* item = new QListWidgetItem(control::controller_name(k), controllers_);
    item->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled);
    item->setCheckState(k == control::ControllerKind::hosm ? Qt::Checked : Qt::Unchecked);
  }
  form->addRow(tr("Controllers"), controllers_);

  axes_ = new QTableWidget(0, 4, this);
  axes_->setObjectName("sweepAxes");
  axes_->setHorizontalHeaderLabels({tr("Key"), tr("Kind"), tr("Settings"), tr("Rel.")});
  axes_->horizontalHeaderItem(kSettingsCol)
      ->setToolTip(tr("The spec's fields as name=value: linear/log from to count; uniform, log_uniform, lhs "
                      "min max; normal mean sd; truncated_normal mean sd min max; values=a,b,c"));
  axes_->horizontalHeaderItem(kRelativeCol)->setToolTip(tr("Every number a factor of the base's value"));
  axes_->horizontalHeader()->setSectionResizeMode(kSettingsCol, QHeaderView::Stretch);
  axes_->verticalHeader()->setVisible(false);
  axes_->setMinimumHeight(110);
  top->addWidget(axes_);
  auto* axis_buttons = new QHBoxLayout;
  auto* add = new QPushButton(tr("Add axis"), this);
  auto* remove = new QPushButton(tr("Remove axis"), this);
  axis_buttons->addWidget(add);
  axis_buttons->addWidget(remove);
  draws_ = new QSpinBox(this);
  draws_->setRange(1, 100000);
  draws_->setValue(100);
  draws_->setToolTip(tr("Random draws per grid point (random axes only)"));
  seed_ = new QSpinBox(this);
  seed_->setRange(0, 2'000'000'000);
  seed_->setValue(1);
  axis_buttons->addWidget(new QLabel(tr("Draws"), this));
  axis_buttons->addWidget(draws_);
  axis_buttons->addWidget(new QLabel(tr("Seed"), this));
  axis_buttons->addWidget(seed_);
  top->addLayout(axis_buttons);
  connect(add, &QPushButton::clicked, this, [this] {
    add_axis_row(json{{"key", "gains.hosm_W"}, {"kind", "linear"}});
    on_kind_or_key_changed(axes_->rowCount() - 1);
  });
  connect(remove, &QPushButton::clicked, this, [this] {
    if (axes_->rowCount() > 0)
      axes_->removeRow(axes_->currentRow() >= 0 ? axes_->currentRow() : axes_->rowCount() - 1);
  });

  auto* run_row = new QHBoxLayout;
  run_ = new QPushButton(tr("Run sweep"), this);
  run_->setObjectName("sweepRun");
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setObjectName("sweepCancel");
  save_ = new QPushButton(tr("Save results..."), this);
  save_->setObjectName("sweepSave");
  run_row->addWidget(run_);
  run_row->addWidget(cancel_);
  run_row->addWidget(save_);
  top->addLayout(run_row);
  progress_ = new QProgressBar(this);
  progress_->setObjectName("sweepProgress");
  progress_->setRange(0, 1);
  progress_->setValue(0);
  top->addWidget(progress_);
  rate_ = new QLabel(this);
  rate_->setObjectName("sweepRate");
  top->addWidget(rate_);
  message_ = new QLabel(this);
  message_->setObjectName("sweepMessage");
  message_->setWordWrap(true);
  message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  top->addWidget(message_);

  auto* results = new QWidget;
  auto* bottom = new QVBoxLayout(results);
  bottom->setContentsMargins(0, 0, 0, 0);
  split->addWidget(results);
  split->setStretchFactor(1, 1);
  split->setSizes({340, 400});
  auto* view_row = new QHBoxLayout;
  metric_ = new QComboBox(this);
  metric_->setObjectName("sweepMetric");
  for (const auto& f : model::kMetricFields) metric_->addItem(QString("%1 [%2]").arg(f.label, f.unit), f.key);
  plot_controller_ = new QComboBox(this);
  plot_controller_->setObjectName("sweepPlotController");
  plot_controller_->setToolTip(tr("The heat map's controller"));
  view_row->addWidget(new QLabel(tr("Metric"), this));
  view_row->addWidget(metric_, 1);
  view_row->addWidget(plot_controller_);
  bottom->addLayout(view_row);
  plots_ = new SweepPlots(this);
  bottom->addWidget(plots_, 1);

  connect(preset_, &QComboBox::currentIndexChanged, this, &SweepDock::on_preset_changed);
  connect(run_, &QPushButton::clicked, this, &SweepDock::run);
  connect(cancel_, &QPushButton::clicked, this, &SweepDock::cancel);
  connect(save_, &QPushButton::clicked, this, [this] {
    const QString p =
        QFileDialog::getSaveFileName(this, tr("Save sweep results"), "results.csv", tr("CSV (*.csv)"));
    if (p.isEmpty()) return;
    if (const QString e = save_results(p); !e.isEmpty())
      set_message(e, true);
    else
      set_message(tr("Saved %1").arg(p), false);
  });
  connect(metric_, &QComboBox::currentIndexChanged, this, &SweepDock::refresh_plots);
  connect(plot_controller_, &QComboBox::currentIndexChanged, this, &SweepDock::refresh_plots);
  connect(&runner_, &SweepRunner::rowsAdded, this, &SweepDock::on_rows_added);
  connect(&runner_, &SweepRunner::finished, this, &SweepDock::on_finished);
  connect(plots_, &SweepPlots::pointClicked, this, &SweepDock::open_point);
  update_buttons();
}

void SweepDock::add_axis_row(const json& axis) {
  const int row = axes_->rowCount();
  axes_->insertRow(row);
  auto* key = key_box(axes_);
  key->setCurrentText(QString::fromStdString(axis.value("key", std::string("gains.hosm_W"))));
  auto* kind = new QComboBox(axes_);
  for (const char* k : model::kAxisKindNames) kind->addItem(k);
  kind->setCurrentText(QString::fromStdString(axis.value("kind", std::string("linear"))));
  axes_->setCellWidget(row, kKeyCol, key);
  axes_->setCellWidget(row, kKindCol, kind);
  axes_->setItem(row, kSettingsCol, new QTableWidgetItem(format_settings(axis)));
  auto* rel = new QTableWidgetItem;
  rel->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled);
  rel->setCheckState(axis.value("relative", false) ? Qt::Checked : Qt::Unchecked);
  axes_->setItem(row, kRelativeCol, rel);
  // The row of a widget is looked up when it changes (rows above it may have been removed).
  auto changed = [this, key] {
    for (int r = 0; r < axes_->rowCount(); ++r)
      if (axes_->cellWidget(r, kKeyCol) == key) on_kind_or_key_changed(r);
  };
  connect(key, &QComboBox::currentIndexChanged, this, changed);
  connect(kind, &QComboBox::currentIndexChanged, this, changed);
}

void SweepDock::on_kind_or_key_changed(int row) {
  const auto* key = static_cast<QComboBox*>(axes_->cellWidget(row, kKeyCol));
  const auto* kind = static_cast<QComboBox*>(axes_->cellWidget(row, kKindCol));
  const auto k = model::resolve_scenario_key(key->currentText().toStdString());
  if (!std::holds_alternative<model::ScenarioKey>(k)) return;
  const auto& sk = std::get<model::ScenarioKey>(k);
  const bool relative = axes_->item(row, kRelativeCol)->checkState() == Qt::Checked;
  const double v = relative ? 1.0 : model::get_scenario_value(editor_scenario_(), sk);
  axes_->item(row, kSettingsCol)
      ->setText(default_settings(static_cast<model::AxisKind>(kind->currentIndex()), v, sk.spec->integer));
}

void SweepDock::on_preset_changed() {
  const QString path = preset_->currentData().toString();
  if (path.isEmpty()) {  // (custom)
    preset_base_ = nullptr;
    preset_dir_.clear();
    preset_name_.clear();
    editor_base_->setChecked(true);
    return;
  }
  std::ifstream f(path.toStdString());
  const auto doc = json::parse(f, nullptr, false);
  if (!doc.is_object()) {
    set_message(tr("%1 is not a JSON object").arg(path), true);
    return;
  }
  preset_name_ = preset_->currentText();
  set_spec_document(doc, QFileInfo(path).absolutePath());
  editor_base_->setChecked(false);
  set_message(QString::fromStdString(doc.value("description", std::string())), false);
}

bool SweepDock::select_preset(const QString& name) {
  const int i = preset_->findText(name);
  if (i < 1) return false;
  preset_->setCurrentIndex(i);
  return true;
}

void SweepDock::set_spec_document(const json& doc, const QString& base_dir) {
  preset_base_ = doc.contains("base") ? doc["base"] : json("paper");
  preset_dir_ = base_dir;
  if (doc.contains("controllers") && doc["controllers"].is_array()) {
    for (int i = 0; i < controllers_->count(); ++i) {
      bool on = false;
      for (const auto& c : doc["controllers"])
        on = on || (c.is_string() && controllers_->item(i)->text().toStdString() == c.get<std::string>());
      controllers_->item(i)->setCheckState(on ? Qt::Checked : Qt::Unchecked);
    }
  }
  axes_->setRowCount(0);
  if (doc.contains("axes") && doc["axes"].is_array())
    for (const auto& a : doc["axes"])
      if (a.is_object()) add_axis_row(a);
  if (doc.contains("points") && doc["points"].is_number_integer()) draws_->setValue(doc["points"].get<int>());
  if (doc.contains("seed") && doc["seed"].is_number_integer()) seed_->setValue(doc["seed"].get<int>());
}

json SweepDock::spec_document() const {
  json doc{{"format", model::kSweepFormat}, {"version", model::kSweepFormatVersion}};
  doc["name"] = preset_name_.isEmpty() ? std::string("workbench") : preset_name_.toStdString();
  if (editor_base_->isChecked() || preset_base_.is_null())
    doc["base"] = model::scenario_to_json_value(editor_scenario_());
  else
    doc["base"] = preset_base_;
  json controllers = json::array();
  for (int i = 0; i < controllers_->count(); ++i)
    if (controllers_->item(i)->checkState() == Qt::Checked)
      controllers.push_back(controllers_->item(i)->text().toStdString());
  doc["controllers"] = controllers;
  json axes = json::array();
  bool random = false;
  for (int r = 0; r < axes_->rowCount(); ++r) {
    json a = parse_settings(axes_->item(r, kSettingsCol)->text());
    a["key"] = static_cast<QComboBox*>(axes_->cellWidget(r, kKeyCol))->currentText().toStdString();
    const auto kind = static_cast<QComboBox*>(axes_->cellWidget(r, kKindCol))->currentIndex();
    a["kind"] = model::kAxisKindNames[kind];
    random = random || kind > static_cast<int>(model::AxisKind::log);
    if (axes_->item(r, kRelativeCol)->checkState() == Qt::Checked) a["relative"] = true;
    axes.push_back(a);
  }
  doc["axes"] = axes;
  if (random) doc["points"] = draws_->value();
  doc["seed"] = seed_->value();
  return doc;
}

std::variant<model::SweepSpec, std::string> SweepDock::build_spec() const {
  auto spec = model::sweep_spec_from_json_value(spec_document(), preset_dir_.toStdString(), "workbench");
  if (const auto* s = std::get_if<model::SweepSpec>(&spec); s && s->point_count() > kMaxPoints)
    return std::to_string(s->point_count()) + " points: the workbench keeps every row and runs at most " +
           std::to_string(kMaxPoints) + "; run it with smc-sim sweep";
  return spec;
}

bool SweepDock::run() {
  if (runner_.running()) return false;
  auto spec = build_spec();
  if (const auto* e = std::get_if<std::string>(&spec)) {
    set_message(QString::fromStdString(*e), true);
    return false;
  }
  auto& s = std::get<model::SweepSpec>(spec);
  const QString ctrl = plot_controller_->currentText();
  {
    const QSignalBlocker block(plot_controller_);
    plot_controller_->clear();
    for (const auto c : s.controllers) plot_controller_->addItem(control::controller_name(c));
    plot_controller_->setCurrentText(ctrl);
  }
  progress_->setRange(0, static_cast<int>(s.point_count()));
  progress_->setValue(0);
  set_message(tr("%1 points running").arg(s.point_count()), false);
  plots_->clear();
  runner_.start(std::move(s), jobs_);
  update_buttons();
  return true;
}

void SweepDock::cancel() {
  runner_.cancel();
  set_message(tr("cancelling: the points under way finish"), false);
}

void SweepDock::on_rows_added() {
  progress_->setValue(static_cast<int>(runner_.rows().size()));
  rate_->setText(tr("%1 / %2 points, %3 points/s, %4 s")
                     .arg(runner_.rows().size())
                     .arg(runner_.total())
                     .arg(runner_.rate_per_s(), 0, 'f', 0)
                     .arg(runner_.elapsed_s(), 0, 'f', 1));
  refresh_plots();
}

void SweepDock::on_finished(bool cancelled) {
  std::size_t counts[5] = {};
  for (const auto& r : runner_.rows()) ++counts[static_cast<int>(r.result.status)];
  QStringList parts;
  for (int i = 0; i < 5; ++i)
    if (counts[i])
      parts << QString("%1 %2").arg(counts[i]).arg(
          model::point_status_name(static_cast<model::PointStatus>(i)));
  set_message((cancelled ? tr("cancelled after %1 of %2 points: ") : tr("complete, %1 of %2 points: "))
                      .arg(runner_.rows().size())
                      .arg(runner_.total()) +
                  parts.join(", ") + tr(". Click a point to open its run."),
              false);
  on_rows_added();
  update_buttons();
}

void SweepDock::refresh_plots() {
  if (!runner_.spec()) return;
  plots_->show(*runner_.spec(), runner_.rows(),
               static_cast<std::size_t>(std::max(0, metric_->currentIndex())),
               static_cast<std::size_t>(std::max(0, plot_controller_->currentIndex())));
}

QString SweepDock::save_results(const QString& path) const {
  if (!runner_.spec()) return tr("no sweep has run");
  const auto e = io::write_file_atomic(path.toStdString(), runner_.results_csv());
  return QString::fromStdString(e);
}

bool SweepDock::open_point(std::size_t k) {
  const auto* spec = runner_.spec();
  if (!spec || !runner_.row(k)) return false;
  auto s = model::point_scenario(*spec, k);
  if (const auto* e = std::get_if<std::string>(&s)) {
    set_message(tr("point %1: %2").arg(k).arg(QString::fromStdString(*e)), true);
    return false;
  }
  emit openRun(std::get<model::Scenario>(s),
               QString("sweep %1 #%2").arg(QString::fromStdString(spec->name)).arg(k));
  return true;
}

void SweepDock::set_message(const QString& text, bool error) {
  message_->setText(text);
  message_->setStyleSheet(error ? "color: #b00000;" : "");
}

void SweepDock::update_buttons() {
  run_->setEnabled(!runner_.running());
  cancel_->setEnabled(runner_.running());
  save_->setEnabled(!runner_.running() && !runner_.rows().empty());
}

}  // namespace smc::ui
