#include "ui/scenario_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>
#include <cmath>

#include "control/gain_check.h"
#include "model/gain_bounds.h"
#include "model/load.h"
#include "ui/param_form.h"
#include "ui/wheel_guard.h"

namespace smc::ui {
namespace {

QGroupBox* group(const QString& title, QWidget* parent) {
  auto* g = new QGroupBox(title, parent);
  new QVBoxLayout(g);
  return g;
}

}  // namespace

ScenarioPanel::ScenarioPanel(QWidget* parent) : QWidget(parent), scenario_(model::paper_scenario()) {
  auto* top = new QVBoxLayout(this);

  auto* ctl = group(tr("Controller"), this);
  controller_ = new QComboBox(ctl);
  controller_->setObjectName("controller");
  for (auto k : control::kAllControllerKinds)
    controller_->addItem(QString::fromUtf8(control::controller_name(k)), static_cast<int>(k));
  ctl->layout()->addWidget(controller_);
  gains_ = new ParamForm(rows_of(control::controller_gain_table(), &model::Scenario::gains), ctl, true);
  gains_->setObjectName("gainEditor");
  ctl->layout()->addWidget(gains_);
  condition_ = new QLabel(ctl);
  condition_->setObjectName("gainCondition");
  condition_->setWordWrap(true);
  condition_->setTextFormat(Qt::RichText);
  ctl->layout()->addWidget(condition_);
  condition_help_ = new QLabel(ctl);
  condition_help_->setObjectName("gainConditionHelp");
  condition_help_->setWordWrap(true);
  condition_help_->setTextFormat(Qt::RichText);
  condition_help_->setStyleSheet("color: #505050;");
  ctl->layout()->addWidget(condition_help_);
  top->addWidget(ctl);

  auto* ld = group(tr("Load"), this);
  load_ = new QComboBox(ld);
  load_->setObjectName("loadCondition");
  load_->addItem(tr("nominal"), static_cast<int>(model::LoadCondition::nominal));
  load_->addItem(tr("high inertia (J doubled)"), static_cast<int>(model::LoadCondition::high_inertia));
  load_->addItem(tr("DC-motor load"), static_cast<int>(model::LoadCondition::dc_load));
  ld->layout()->addWidget(load_);
  dc_amplitude_ =
      new ParamForm(pick(rows_of(model::load_param_table(), &model::Scenario::load), {"T0_N_m"}), ld);
  ld->layout()->addWidget(dc_amplitude_);
  friction_ = new QCheckBox(tr("Friction (eq. 3)"), ld);
  friction_->setObjectName("friction");
  ld->layout()->addWidget(friction_);
  top->addWidget(ld);

  auto* ref = group(tr("Reference"), this);
  reference_ = new QComboBox(ref);
  reference_->setObjectName("referenceKind");
  for (int k = 0; k < static_cast<int>(control::kReferenceKindCount) - 1; ++k)  // table: only with a table
    reference_->addItem(
        QString::fromUtf8(control::reference_kind_name(static_cast<control::ReferenceKind>(k))), k);
  ref->layout()->addWidget(reference_);
  reference_form_ =
      new ParamForm(rows_of(control::reference_param_table(), &model::Scenario::reference), ref);
  ref->layout()->addWidget(reference_form_);
  top->addWidget(ref);

  auto* rt = group(tr("Rates and run length"), this);
  auto rate_rows = pick(rows_of(control::drive_param_table(), &model::Scenario::drive),
                        {"f_current_Hz", "position_divider"});
  for (auto& r :
       pick(rows_of(model::sim_param_table(), &model::Scenario::sim), {"output_divider", "duration_s"}))
    rate_rows.push_back(r);
  rates_ = new ParamForm(rate_rows, rt);
  rt->layout()->addWidget(rates_);
  top->addWidget(rt);

  auto* reset = new QPushButton(tr("Reset to paper values"), this);
  reset->setObjectName("resetPaper");
  reset->setToolTip(tr("The paper scenario (spec section 6) for the selected controller and load condition"));
  top->addWidget(reset);
  message_ = new QLabel(this);
  message_->setObjectName("validationMessage");
  message_->setWordWrap(true);
  message_->setStyleSheet("color: #b00000;");
  top->addWidget(message_);
  top->addStretch(1);

  for (auto* f : {gains_, dc_amplitude_, reference_form_, rates_}) {
    connect(f, &ParamForm::edited, this, &ScenarioPanel::on_edited);
    connect(f, &ParamForm::committed, this, &ScenarioPanel::committed);
  }
  const auto edit_and_commit = [this] {
    if (loading_) return;
    on_edited();
    emit committed();
  };
  connect(controller_, &QComboBox::currentIndexChanged, this, edit_and_commit);
  connect(load_, &QComboBox::currentIndexChanged, this, [this] {
    if (loading_) return;
    // A new condition starts from its preset (inertia, amplitude, ramp) - as in the paper's tables.
    scenario_.load = model::load_preset(static_cast<model::LoadCondition>(load_->currentData().toInt()));
    const QSignalBlocker b(dc_amplitude_);
    dc_amplitude_->load(scenario_);
    on_edited();
    emit committed();
  });
  connect(friction_, &QCheckBox::toggled, this, edit_and_commit);
  connect(reference_, &QComboBox::currentIndexChanged, this, edit_and_commit);
  connect(reset, &QPushButton::clicked, this, &ScenarioPanel::resetToPaper);
  WheelGuard::install(this);
  setScenario(scenario_);
}

void ScenarioPanel::setScenario(const model::Scenario& s) {
  loading_ = true;
  scenario_ = s;
  controller_->setCurrentIndex(controller_->findData(static_cast<int>(s.controller)));
  load_->setCurrentIndex(std::max(0, load_->findData(static_cast<int>(s.load.condition))));
  friction_->setChecked(s.plant.friction_enabled != 0.0);
  refresh_reference_items();
  reference_->setCurrentIndex(std::max(0, reference_->findData(static_cast<int>(s.reference.ref_kind))));
  for (auto* f : {gains_, dc_amplitude_, reference_form_, rates_}) f->load(s);
  loading_ = false;
  on_edited();
  emit committed();
}

void ScenarioPanel::refresh_reference_items() {
  const int table = static_cast<int>(control::ReferenceKind::table);
  const int at = reference_->findData(table);
  const QSignalBlocker block(reference_);
  if (scenario_.reference_table && at < 0) {
    reference_->addItem(QString::fromUtf8(control::reference_kind_name(control::ReferenceKind::table)),
                        table);
    const auto& t = *scenario_.reference_table;
    reference_->setItemData(reference_->count() - 1,
                            tr("The scenario's reference table: %1 nodes over [%2, %3] s")
                                .arg(t.t.size())
                                .arg(t.t.front())
                                .arg(t.t.back()),
                            Qt::ToolTipRole);
  } else if (!scenario_.reference_table && at >= 0) {
    if (reference_->currentIndex() == at) reference_->setCurrentIndex(0);
    reference_->removeItem(at);
  }
}

void ScenarioPanel::setReferenceTable(model::OwnedReferenceTable table) {
  scenario_.reference_table = std::move(table);
  // The item is re-added so its tooltip describes the new table.
  const int at = reference_->findData(static_cast<int>(control::ReferenceKind::table));
  if (at >= 0) {
    const QSignalBlocker block(reference_);
    reference_->removeItem(at);
  }
  refresh_reference_items();
  {
    const QSignalBlocker block(reference_);
    reference_->setCurrentIndex(reference_->findData(static_cast<int>(control::ReferenceKind::table)));
  }
  on_edited();
  emit committed();
}

void ScenarioPanel::resetToPaper() {
  setScenario(model::paper_scenario(static_cast<control::ControllerKind>(controller_->currentData().toInt()),
                                    static_cast<model::LoadCondition>(load_->currentData().toInt())));
}

void ScenarioPanel::on_edited() {
  if (loading_) return;
  scenario_.controller = static_cast<control::ControllerKind>(controller_->currentData().toInt());
  scenario_.plant.friction_enabled = friction_->isChecked() ? 1.0 : 0.0;
  if (reference_->currentIndex() >= 0) scenario_.reference.ref_kind = reference_->currentData().toDouble();
  refresh_filters();
  for (auto* f : {gains_, dc_amplitude_, reference_form_, rates_}) f->apply(scenario_);
  errors_.clear();
  for (auto* f : {gains_, dc_amplitude_, reference_form_, rates_}) errors_ << f->errors();
  if (errors_.isEmpty())
    for (const auto& e : model::validate_scenario(scenario_)) errors_ << QString::fromStdString(e);
  message_->setText(errors_.isEmpty() ? QString() : tr("Cannot run: %1").arg(errors_.join("\n")));
  refresh_condition();
  emit changed();
}

void ScenarioPanel::refresh_filters() {
  const auto kind = scenario_.controller;
  gains_->filter([kind](const char* key) { return control::controller_uses_gain(kind, key); });
  const auto rk = control::reference_kind(scenario_.reference);
  reference_form_->filter([rk](const char* key) { return reference_field_applies(key, rk); });
  dc_amplitude_->setVisible(static_cast<int>(scenario_.load.condition) ==
                            static_cast<int>(model::LoadCondition::dc_load));
}

void ScenarioPanel::refresh_condition() {
  const bool hosm = scenario_.controller == control::ControllerKind::hosm;
  condition_->setVisible(hosm);
  condition_help_->setVisible(hosm);
  if (!hosm || !errors_.isEmpty()) {
    condition_->setText(tr("eq. 8: fix the parameters first"));
    condition_help_->clear();
    return;
  }
  const auto gb = model::estimate_gain_bounds(scenario_);
  const auto& g = scenario_.gains;
  bool any_fails = false, lambda_unbounded = false;
  double Phi_worst = 0;
  auto line = [&](const char* what, double Phi) {
    const control::SuperTwistingBounds b{Phi, gb.Gamma_m, gb.Gamma_M};
    const auto c = control::check_super_twisting_gains(g.hosm_W, g.hosm_lambda, g.hosm_rho, b);
    any_fails = any_fails || !c.ok;
    if (!std::isfinite(c.lambda_min)) {
      lambda_unbounded = true;
      Phi_worst = std::max(Phi_worst, Phi);
    }
    const QString verdict =
        c.ok ? "<b style='color:#007000'>holds</b>" : "<b style='color:#a05000'>fails</b>";
    const QString lambda_min =
        std::isfinite(c.lambda_min) ? QString::number(c.lambda_min, 'g', 4) : tr("&infin;");
    return tr("eq. 8 %1 (%2, &Phi; = %3): W<sub>min</sub> = %4 (W = %5), &lambda;<sub>min</sub> = %6 "
              "(&lambda; = %7)%8")
        .arg(verdict, QString::fromLatin1(what))
        .arg(Phi, 0, 'g', 4)
        .arg(c.W_min, 0, 'g', 4)
        .arg(g.hosm_W)
        .arg(lambda_min)
        .arg(g.hosm_lambda)
        .arg(c.rho_ok ? QString() : tr(", &rho; must be in (0, 0.5]"));
  };
  condition_->setText(line("with Coulomb reversal", gb.phi.total()) + "<br>" +
                      line("smooth terms only", gb.phi.without_coulomb()) +
                      tr("<br>&Gamma;<sub>m</sub> = %1, &Gamma;<sub>M</sub> = %2")
                          .arg(gb.Gamma_m, 0, 'g', 4)
                          .arg(gb.Gamma_M, 0, 'g', 4));
  // What a verdict means for the user: eq. 8 is sufficient, not necessary, with worst-case bounds.
  QString help;
  if (!any_fails) {
    help = tr("Finite-time convergence of s to 0 is guaranteed for disturbances within these bounds.");
  } else {
    help =
        tr("No guarantee, not a fault: eq. 8 is a sufficient condition against the worst-case "
           "disturbance &Phi; estimated from the model, so the run may still track well (the paper's own "
           "gains fail it at a friction reversal). Check the plots.");
    if (lambda_unbounded)
      help +=
          tr(" &lambda;<sub>min</sub> = &infin; means that no &lambda; satisfies eq. 8 while W &le; &Phi;: "
             "W above %1 is needed first.")
              .arg(Phi_worst, 0, 'g', 4);
  }
  condition_help_->setText(help);
}

}  // namespace smc::ui
