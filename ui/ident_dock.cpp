// The Identify dock: its form (source, tests, keys to fit), Run / Cancel and the progress. The
// results - plot, estimates, diff, Accept - are in ident_dock_results.cpp.
#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QStackedWidget>
#include <QStandardItemModel>
#include <QTabWidget>
#include <QVBoxLayout>
#include <algorithm>

#include "model/param_table.h"
#include "ui/ident_dock.h"
#include "ui/param_form.h"
#include "ui/param_rows.h"
#include "ui/scenario_panel.h"

namespace smc::ui {

namespace {

constexpr int kKeyRole = Qt::UserRole;

const char* test_name(control::IdentTest t) {
  return control::kIdentTestNames.names[static_cast<int>(t)];
}

// The test a parameter row belongs to: its help begins with the test's name ("dc: first current
// level"); none for the row that picks the test.
control::IdentTest test_of_row(const control::ParamSpec& spec) {
  const std::string_view help(spec.help);
  for (int k = 1; k < static_cast<int>(control::kIdentTestNames.count); ++k) {
    const std::string prefix = std::string(control::kIdentTestNames.names[k]) + ":";
    if (help.starts_with(prefix)) return static_cast<control::IdentTest>(k);
  }
  return control::IdentTest::none;
}

std::vector<ParamRow> test_rows() {
  std::vector<ParamRow> rows;
  for (auto& r : rows_of(control::ident_param_table(), &model::Scenario::ident))
    if (test_of_row(*r.spec) != control::IdentTest::none) rows.push_back(std::move(r));
  return rows;
}

}  // namespace

IdentDock::IdentDock(ScenarioPanel* editor, QWidget* parent) : QWidget(parent), editor_(editor) {
  setObjectName("identDockWidget");
  auto* top = new QVBoxLayout(this);

  auto* buttons = new QHBoxLayout;
  run_ = new QPushButton(tr("Run tests and fit"), this);
  run_->setObjectName("identRun");
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setObjectName("identCancel");
  progress_ = new QProgressBar(this);
  progress_->setObjectName("identProgress");
  progress_->setRange(0, 1000);
  progress_->setValue(0);
  buttons->addWidget(run_);
  buttons->addWidget(cancel_);
  buttons->addWidget(progress_, 1);
  top->addLayout(buttons);
  status_ = new QLabel(this);
  status_->setObjectName("identStatus");
  status_->setWordWrap(true);
  top->addWidget(status_);
  message_ = new QLabel(this);
  message_->setObjectName("identMessage");
  message_->setWordWrap(true);
  message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  top->addWidget(message_);
  // What to run on one page, what came of it on the other (Run turns to it).
  pages_ = new QTabWidget(this);
  pages_->setObjectName("identPages");
  auto* setup_scroll = new QScrollArea(pages_);
  auto* setup = new QWidget(setup_scroll);
  auto* sv = new QVBoxLayout(setup);
  sv->addWidget(build_source());
  sv->addWidget(build_tests());
  sv->addWidget(build_fit());
  sv->addStretch(1);
  setup_scroll->setWidget(setup);
  setup_scroll->setWidgetResizable(true);
  pages_->addTab(setup_scroll, tr("Setup"));
  pages_->addTab(build_results(), tr("Results"));
  top->addWidget(pages_, 1);

  connect(run_, &QPushButton::clicked, this, &IdentDock::run);
  connect(cancel_, &QPushButton::clicked, this, &IdentDock::cancel);
  connect(&runner_, &IdentRunner::progressed, this, &IdentDock::on_progress);
  connect(&runner_, &IdentRunner::finished, this, &IdentDock::on_finished);
  connect(editor_, &ScenarioPanel::committed, this, &IdentDock::refresh_diff);
  refresh_test_rows();
  refresh_default_fit();
  update_buttons();
}

QWidget* IdentDock::build_source() {
  auto* box = new QGroupBox(tr("Source"), this);
  auto* v = new QVBoxLayout(box);
  source_ = new QComboBox(box);
  source_->setObjectName("identSource");
  source_->addItem(tr("Simulator (the editor's scenario)"));
  source_->addItem(tr("Folder of recordings"));
  source_->addItem(tr("Target"));
  source_->setItemData(0, tr("Runs the tests in the embedded simulator, on a hidden machine if one is given"),
                       Qt::ToolTipRole);
  source_->setItemData(1,
                       tr("DIR/<test>/recording.csv or samples.csv with run.json: the folders of "
                          "smc-sim identify --run-tests and smc-link identify"),
                       Qt::ToolTipRole);
  source_->setItemData(2,
                       tr("Runs the tests on the target connected in the Target panel, recorded to a folder "
                          "under the recordings folder (smc-link identify's layout)"),
                       Qt::ToolTipRole);
  v->addWidget(source_);
  source_pages_ = new QStackedWidget(box);
  machine_ = new QPlainTextEdit(source_pages_);
  machine_->setObjectName("identMachine");
  machine_->setPlaceholderText(
      tr("Hidden machine (the fit does not see it): one group.key=value a line, e.g. plant.R_r_Ohm=0.975"));
  machine_->setToolTip(
      tr("The simulated machine's plant, inverter and sensors differ from the scenario by these "
         "assignments, as smc-sim identify --run-tests --machine-set; empty: the scenario's own machine"));
  machine_->setMaximumHeight(70);
  source_pages_->addWidget(machine_);
  auto* folder_page = new QWidget(source_pages_);
  auto* h = new QHBoxLayout(folder_page);
  h->setContentsMargins(0, 0, 0, 0);
  folder_ = new QLineEdit(folder_page);
  folder_->setObjectName("identFolder");
  folder_->setPlaceholderText(tr("DIR with dc/, ac/, no_load/, coast/"));
  auto* browse = new QPushButton(tr("Browse..."), folder_page);
  h->addWidget(folder_, 1);
  h->addWidget(browse);
  source_pages_->addWidget(folder_page);
  target_label_ = new QLabel(
      tr("No target: connect one in the Target panel (and no hardware run under way)."), source_pages_);
  target_label_->setWordWrap(true);
  source_pages_->addWidget(target_label_);
  v->addWidget(source_pages_);
  if (auto* m = qobject_cast<QStandardItemModel*>(source_->model())) m->item(2)->setEnabled(false);

  connect(source_, &QComboBox::currentIndexChanged, source_pages_, &QStackedWidget::setCurrentIndex);
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString d =
        QFileDialog::getExistingDirectory(this, tr("Folder of identification recordings"), folder_->text());
    if (!d.isEmpty()) folder_->setText(d);
  });
  return box;
}

QWidget* IdentDock::build_tests() {
  auto* box = new QGroupBox(tr("Tests"), this);
  auto* v = new QVBoxLayout(box);
  auto* h = new QHBoxLayout;
  for (int k = 1; k < static_cast<int>(control::kIdentTestNames.count); ++k) {
    const auto t = static_cast<control::IdentTest>(k);
    auto* c = new QCheckBox(QString::fromUtf8(test_name(t)), box);
    c->setObjectName(QString("identTest_") + test_name(t));
    c->setChecked(true);
    test_boxes_[t] = c;
    h->addWidget(c);
    connect(c, &QCheckBox::toggled, this, [this] {
      refresh_test_rows();
      refresh_default_fit();
    });
  }
  h->addStretch(1);
  v->addLayout(h);
  test_form_ = new ParamForm(test_rows(), box);
  test_form_->setObjectName("identTestForm");
  model::Scenario shown;
  shown.ident = ident_;
  test_form_->load(shown);
  connect(test_form_, &ParamForm::edited, this, [this] {
    model::Scenario s;
    s.ident = ident_;
    test_form_->apply(s);
    ident_ = s.ident;
  });
  v->addWidget(test_form_);
  return box;
}

QWidget* IdentDock::build_fit() {
  auto* box = new QGroupBox(tr("Fit"), this);
  auto* form = new QFormLayout(box);
  fit_list_ = new QListWidget(box);
  fit_list_->setObjectName("identFitKeys");
  fit_list_->setMinimumHeight(110);
  const model::PlantParams start = editor_->scenario().plant;
  for (const auto& row : model::plant_param_table()) {
    const std::string key = std::string("plant.") + row.spec.key;
    auto* item = new QListWidgetItem(
        QString("%1  (%2, %3)").arg(QString::fromStdString(key), row.spec.symbol, row.spec.unit), fit_list_);
    item->setData(kKeyRole, QString::fromStdString(key));
    item->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled);
    item->setCheckState(Qt::Unchecked);
    QString tip = param_tooltip(row.spec);
    if (auto why = identify::check_fit_keys({key}, start)) {
      item->setFlags(Qt::ItemIsUserCheckable);  // listed, not enabled: the reason is its tooltip
      tip = QString::fromStdString(*why);
    }
    item->setToolTip(tip);
  }
  connect(fit_list_, &QListWidget::itemChanged, this, [this] { fit_touched_ = true; });
  form->addRow(tr("Keys"), fit_list_);
  iterations_ = new QSpinBox(box);
  iterations_->setRange(1, 1000);
  iterations_->setValue(identify::IdentifyOptions{}.max_iterations);
  iterations_->setToolTip(tr("Solver iterations per pass (two passes: the second reweights the channels)"));
  form->addRow(tr("Iterations"), iterations_);
  return box;
}

void IdentDock::refresh_test_rows() {
  const auto chosen = tests();
  test_form_->filter([&chosen](const char* key) {
    for (const auto& r : control::ident_param_table())
      if (std::string_view(r.spec.key) == key)
        return std::find(chosen.begin(), chosen.end(), test_of_row(r.spec)) != chosen.end();
    return false;
  });
}

void IdentDock::refresh_default_fit() {
  if (fit_touched_) return;
  // As smc-sim identify --run-tests: the default keys, and the friction when a test turns the shaft.
  QStringList keys;
  for (const char* k : identify::kDefaultFit) keys << QString("plant.") + k;
  const auto chosen = tests();
  const auto turns = [&](control::IdentTest t) {
    return std::find(chosen.begin(), chosen.end(), t) != chosen.end();
  };
  if (turns(control::IdentTest::no_load) || turns(control::IdentTest::coast))
    keys << "plant.F_c_N_m"
         << "plant.F_v_N_m_s_per_rad";
  set_fit_keys(keys);
  fit_touched_ = false;
}

void IdentDock::set_source(SourceKind kind) {
  source_->setCurrentIndex(static_cast<int>(kind));
}

IdentDock::SourceKind IdentDock::source() const {
  return static_cast<SourceKind>(source_->currentIndex());
}

void IdentDock::set_folder(const QString& dir) {
  folder_->setText(dir);
}

void IdentDock::set_hidden_machine(const QStringList& assignments) {
  machine_->setPlainText(assignments.join('\n'));
}

void IdentDock::set_target_source(TargetSourceFactory factory, const QString& label) {
  target_factory_ = std::move(factory);
  target_label_->setText(label);
  if (auto* m = qobject_cast<QStandardItemModel*>(source_->model()))
    m->item(2)->setEnabled(bool(target_factory_));
  update_buttons();
}

void IdentDock::set_tests(const std::vector<control::IdentTest>& tests) {
  for (auto& [t, box] : test_boxes_) {
    const QSignalBlocker block(box);
    box->setChecked(std::find(tests.begin(), tests.end(), t) != tests.end());
  }
  refresh_test_rows();
  refresh_default_fit();
}

std::vector<control::IdentTest> IdentDock::tests() const {
  std::vector<control::IdentTest> out;
  for (const auto& [t, box] : test_boxes_)
    if (box->isChecked()) out.push_back(t);  // the map's order: dc, ac, no_load, coast
  return out;
}

void IdentDock::set_fit_keys(const QStringList& keys) {
  const QSignalBlocker block(fit_list_);
  for (int i = 0; i < fit_list_->count(); ++i) {
    auto* item = fit_list_->item(i);
    item->setCheckState(keys.contains(item->data(kKeyRole).toString()) && (item->flags() & Qt::ItemIsEnabled)
                            ? Qt::Checked
                            : Qt::Unchecked);
  }
  fit_touched_ = true;
}

QStringList IdentDock::fit_keys() const {
  QStringList out;
  for (int i = 0; i < fit_list_->count(); ++i)
    if (fit_list_->item(i)->checkState() == Qt::Checked) out << fit_list_->item(i)->data(kKeyRole).toString();
  return out;
}

std::variant<std::shared_ptr<IdentSource>, QString> IdentDock::make_source() {
  switch (source()) {
    case SourceKind::simulator: {
      std::vector<std::string> sets;
      for (const QString& line : machine_->toPlainText().split('\n', Qt::SkipEmptyParts))
        if (!line.trimmed().isEmpty()) sets.push_back(line.trimmed().toStdString());
      return std::make_shared<SimulatorIdentSource>(std::move(sets));
    }
    case SourceKind::folder:
      return std::make_shared<FolderIdentSource>(folder_->text().trimmed().toStdString());
    case SourceKind::target: {
      QString why;
      if (target_factory_)
        if (auto s = target_factory_(why)) return s;
      return why.isEmpty() ? tr("no target: connect one in the Target panel") : why;
    }
  }
  return tr("unknown source");
}

bool IdentDock::run() {
  if (runner_.running()) return false;
  const auto chosen = tests();
  QString why;
  if (chosen.empty())
    why = tr("choose at least one test");
  else if (!test_form_->errors().isEmpty())
    why = test_form_->errors().join("; ");
  else if (!editor_->valid())
    why = tr("the scenario editor has errors: %1").arg(editor_->errors().join("; "));
  else if (fit_keys().isEmpty())
    why = tr("choose the keys to fit");
  auto source = why.isEmpty() ? make_source() : std::variant<std::shared_ptr<IdentSource>, QString>{why};
  if (auto* e = std::get_if<QString>(&source)) {
    set_message(*e, true);
    return false;
  }
  IdentRequest request{chosen, editor_->scenario()};
  request.scenario.ident = ident_;
  identify::IdentifyOptions options;
  for (const QString& k : fit_keys()) options.fit.push_back(k.toStdString());
  options.max_iterations = iterations_->value();
  followed_test_ = 0;
  auto chosen_source = std::get<std::shared_ptr<IdentSource>>(std::move(source));
  recordings_dir_ = chosen_source->recordings_dir();
  runner_.start(std::move(chosen_source), std::move(request), std::move(options));
  {
    const QSignalBlocker block(trace_test_);
    trace_test_->clear();
    for (const auto t : chosen) trace_test_->addItem(QString::fromUtf8(test_name(t)));
  }
  set_message(recordings_dir_.empty()
                  ? tr("running the tests...")
                  : tr("running the tests, recorded to %1").arg(QString::fromStdString(recordings_dir_)),
              false);
  pages_->setCurrentIndex(1);
  refresh_estimates();
  refresh_diff();
  on_progress();
  update_buttons();
  return true;
}

void IdentDock::on_progress() {
  const auto& st = runner_.status();
  const std::size_t n = runner_.request().tests.size();
  if (st.phase == IdentRunner::Phase::acquiring && n > 0) {
    const auto& traces = runner_.traces();
    const double dur = st.test < traces.size() ? traces[st.test].duration_s : 0.0;
    const double frac = dur > 0 ? std::clamp(st.test_t_s / dur, 0.0, 1.0) : 0.0;
    progress_->setFormat(tr("tests %p%"));
    progress_->setValue(
        static_cast<int>(1000.0 * (static_cast<double>(st.test) + frac) / static_cast<double>(n)));
    const QString name = QString::fromUtf8(test_name(runner_.request().tests[std::min(st.test, n - 1)]));
    status_->setText(dur > 0 ? tr("test %1 of %2 (%3): %4 of %5 s")
                                   .arg(st.test + 1)
                                   .arg(n)
                                   .arg(name)
                                   .arg(std::max(0.0, st.test_t_s), 0, 'f', 2)
                                   .arg(dur, 0, 'g', 3)
                             : tr("test %1 of %2 (%3): loading").arg(st.test + 1).arg(n).arg(name));
    if (st.test != followed_test_ && static_cast<int>(st.test) < trace_test_->count()) {
      followed_test_ = st.test;
      trace_test_->setCurrentIndex(static_cast<int>(st.test));  // the plot follows the test under way
    }
  } else if (st.phase == IdentRunner::Phase::fitting) {
    progress_->setFormat(tr("fit %p%"));
    // Iterations against their budget (up to three passes): an upper bound, so the bar may end early.
    const double budget = 3.0 * iterations_->value();
    progress_->setValue(static_cast<int>(1000.0 * std::min(0.99, st.fit_iterations / budget)));
    status_->setText(tr("fit: pass %1, iteration %2 (%3 in all), cost %4")
                         .arg(st.fit.pass)
                         .arg(st.fit.iteration)
                         .arg(st.fit_iterations)
                         .arg(st.fit.cost, 0, 'g', 4));
  }
  refresh_plot();
}

void IdentDock::on_finished() {
  const auto& st = runner_.status();
  if (st.phase == IdentRunner::Phase::done) {
    const auto& r = *runner_.result();
    progress_->setFormat(tr("done"));
    progress_->setValue(1000);
    set_message(
        tr("identified %1 parameters from %2 tests: %3 iterations, %4 s")
                .arg(r.params.size())
                .arg(runner_.runs().size())
                .arg(r.iterations)
                .arg(r.wall_s, 0, 'f', 2) +
            (recordings_dir_.empty() ? QString()
                                     : tr("; the recordings are in %1 (the Folder source re-fits them)")
                                           .arg(QString::fromStdString(recordings_dir_))),
        false);
  } else {
    progress_->setFormat(runner_.cancelled() ? tr("cancelled") : tr("failed"));
    QString text = runner_.cancelled() ? tr("cancelled") : runner_.error();
    if (runner_.cancelled() && !recordings_dir_.empty())
      text += tr(" (what was recorded is in %1)").arg(QString::fromStdString(recordings_dir_));
    set_message(text, !runner_.cancelled());
  }
  status_->clear();
  refresh_estimates();
  refresh_diff();
  refresh_plot();
  update_buttons();
}

void IdentDock::set_message(const QString& text, bool error) {
  message_->setText(text);
  message_->setStyleSheet(error ? "color: #b00000;" : "");
}

void IdentDock::update_buttons() {
  if (!accept_) return;  // still being built
  const bool busy = runner_.running();
  run_->setEnabled(!busy);
  cancel_->setEnabled(busy);
  const bool have = !busy && runner_.result().has_value();
  accept_->setEnabled(have);
  tune_->setEnabled(have);
  upload_->setEnabled(have && uploader_ && target_factory_);
}

}  // namespace smc::ui
