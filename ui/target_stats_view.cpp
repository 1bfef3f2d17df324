#include "ui/target_stats_view.h"

#include <QFormLayout>
#include <QLabel>
#include <QProgressBar>
#include <algorithm>
#include <cmath>
#include <optional>

#include "hardware/target_stats.h"

namespace smc::ui {

namespace {

const QString kNotReported = QStringLiteral("not reported");
constexpr const char* kQemuNote =
    "Under QEMU with -icount the target's counter counts instructions, not cycles: the figures are "
    "those of a core that runs one instruction per clock, not of the real chip.";

QString us_text(double us) {
  return QString::number(us, 'f', us < 10.0 ? 2 : (us < 100.0 ? 1 : 0));
}

QString pct_text(const std::optional<double>& pct) {
  return pct ? QStringLiteral("%1 %").arg(*pct, 0, 'f', 1) : kNotReported;
}

QString count_or_dash(std::uint32_t v) {
  return v == 0 ? QStringLiteral("-") : QString::number(v);
}

void set_alarm(QLabel* l, bool alarm) {
  l->setStyleSheet(alarm ? QStringLiteral("color:#b00000; font-weight:bold") : QString());
}

}  // namespace

TargetStatsView::TargetStatsView(QWidget* parent) : QGroupBox(tr("Execution"), parent) {
  setObjectName("targetStats");
  setToolTip(tr("The target's execution profile (STATS), asked for every 500 ms while connected"));
  auto* form = new QFormLayout(this);
  add_row(QStringLiteral("rate"), tr("Control rate"),
          tr("Rate of the target's control interrupt (its drive tick), the time one tick may take, and "
             "the interrupts run since start"));
  add_row(QStringLiteral("cost"), tr("Cost mean/max/last"),
          tr("What one control interrupt takes: the mean over the last 1024, the largest since start, the "
             "last one; in the target's counter units (ns for smc-target, which measures wall time; CPU "
             "cycles on a microcontroller) and in µs.\n%1")
              .arg(tr(kQemuNote)));
  load_bar_ = new QProgressBar(this);
  load_bar_->setObjectName("stats:loadBar");
  load_bar_->setRange(0, 100);
  load_bar_->setTextVisible(true);
  load_bar_->setMaximumHeight(fontMetrics().height() + 4);
  const QString load_tip =
      tr("Share of the control period the control interrupt takes (cost per tick x control rate); the "
         "bar is the mean, red when the largest reaches 100 %.\n%1")
          .arg(tr(kQemuNote));
  load_bar_->setToolTip(load_tip);
  form->addRow(tr("Load"), load_bar_);
  add_row(QStringLiteral("load"), QString(), load_tip);
  add_row(QStringLiteral("overruns"), tr("Overruns"),
          tr("Control interrupts that had not finished when the next one was due (a late control "
             "update each); red when > 0. A target without a control interrupt reports 0."));
  add_row(QStringLiteral("jitter"), tr("Jitter max"),
          tr("Largest lateness of a control interrupt's start against its schedule, in µs and in the "
             "target's counter units.\n%1")
              .arg(tr(kQemuNote)));
  add_row(QStringLiteral("stack"), tr("Stack"),
          tr("High-water mark of the target's stack (bytes ever used) against its size"));
  add_row(QStringLiteral("dropped"), tr("Dropped telemetry"),
          tr("TELEMETRY frames the target's link queue dropped because the link was slower than the "
             "telemetry; the control itself is not affected, the plots have gaps"));
  QLabel* note = add_row(QStringLiteral("note"), QString(), QString());
  note->setWordWrap(true);
  note->setAlignment(Qt::AlignLeft | Qt::AlignVCenter);
  clear();
}

QLabel* TargetStatsView::add_row(const QString& key, const QString& name, const QString& tooltip) {
  auto* v = new QLabel(this);
  v->setObjectName(QStringLiteral("stats:%1").arg(key));
  v->setToolTip(tooltip);
  v->setTextInteractionFlags(Qt::TextSelectableByMouse);
  v->setWordWrap(true);  // the dock is narrow; the cost line is long
  auto* form = static_cast<QFormLayout*>(layout());
  if (name.isEmpty()) {
    form->addRow(v);
  } else {
    auto* l = new QLabel(name, this);
    l->setToolTip(tooltip);
    form->addRow(l, v);
  }
  labels_.emplace_back(key, v);
  return v;
}

QLabel* TargetStatsView::valueLabel(const QString& key) const {
  for (const auto& [k, l] : labels_)
    if (k == key) return l;
  return nullptr;
}

void TargetStatsView::set_all(const QString& text) {
  for (const auto& [k, l] : labels_) {
    l->setText(k == QLatin1String("note") ? QString() : text);
    set_alarm(l, false);
  }
  load_bar_->setValue(0);
  load_bar_->setFormat(text);
  load_bar_->setStyleSheet(QString());
}

void TargetStatsView::clear() {
  received_ = 0;
  set_all(QStringLiteral("-"));
}

void TargetStatsView::show_unavailable(const QString& why) {
  set_all(kNotReported);
  valueLabel(QStringLiteral("note"))->setText(why);
}

void TargetStatsView::show_stats(const protocol::TargetStats& s) {
  ++received_;
  const hardware::StatsFigures f = hardware::derive_figures(s);
  const QString unit = QString::fromLatin1(hardware::cycle_unit(s.clock_Hz));

  QString rate = kNotReported;
  if (s.control_Hz != 0)
    rate = tr("%1 Hz (%2 µs a tick), %3 ticks")
               .arg(s.control_Hz)
               .arg(us_text(*f.tick_budget_us))
               .arg(s.control_ticks);
  valueLabel(QStringLiteral("rate"))->setText(rate);

  QString cost = kNotReported;
  if (f.cost_mean_us || f.cost_max_us || f.cost_last_us) {
    const auto us = [](const std::optional<double>& v) { return v ? us_text(*v) : QStringLiteral("-"); };
    cost = tr("%1 / %2 / %3 %4 = %5 / %6 / %7 µs")
               .arg(count_or_dash(s.cycles_mean), count_or_dash(s.cycles_max), count_or_dash(s.cycles_last),
                    unit, us(f.cost_mean_us), us(f.cost_max_us), us(f.cost_last_us));
  }
  valueLabel(QStringLiteral("cost"))->setText(cost);

  const bool saturated = f.load_max_pct && *f.load_max_pct >= 100.0;
  valueLabel(QStringLiteral("load"))
      ->setText(f.load_mean_pct || f.load_max_pct
                    ? tr("mean %1, max %2").arg(pct_text(f.load_mean_pct), pct_text(f.load_max_pct))
                    : kNotReported);
  load_bar_->setValue(f.load_mean_pct ? static_cast<int>(std::lround(std::min(*f.load_mean_pct, 100.0))) : 0);
  load_bar_->setFormat(f.load_mean_pct ? pct_text(f.load_mean_pct) : kNotReported);
  load_bar_->setStyleSheet(saturated ? QStringLiteral("QProgressBar::chunk { background: #e07070; }")
                                     : QString());

  QLabel* over = valueLabel(QStringLiteral("overruns"));
  over->setText(QString::number(s.overruns));
  set_alarm(over, s.overruns > 0);

  valueLabel(QStringLiteral("jitter"))
      ->setText(f.jitter_max_us
                    ? tr("%1 µs (%2 %3)").arg(us_text(*f.jitter_max_us)).arg(s.jitter_max_cycles).arg(unit)
                    : kNotReported);

  valueLabel(QStringLiteral("stack"))
      ->setText(f.stack_use_pct ? tr("%1 of %2 bytes (%3)")
                                      .arg(s.stack_used_bytes)
                                      .arg(s.stack_size_bytes)
                                      .arg(pct_text(f.stack_use_pct))
                                : kNotReported);

  QLabel* dropped = valueLabel(QStringLiteral("dropped"));
  dropped->setText(tr("%1 frames").arg(s.telemetry_dropped));
  set_alarm(dropped, s.telemetry_dropped > 0);

  valueLabel(QStringLiteral("note"))->setText(QString());
}

}  // namespace smc::ui
