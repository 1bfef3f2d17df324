#include "ui/wheel_guard.h"

#include <QAbstractSlider>
#include <QAbstractSpinBox>
#include <QComboBox>
#include <QEvent>
#include <QWidget>

namespace smc::ui {

void WheelGuard::install(QWidget* root) {
  auto* guard = new WheelGuard(root);
  const auto add = [guard](QWidget* w) {
    w->setFocusPolicy(Qt::StrongFocus);
    w->installEventFilter(guard);
  };
  for (auto* w : root->findChildren<QAbstractSlider*>()) add(w);
  for (auto* w : root->findChildren<QAbstractSpinBox*>()) add(w);
  for (auto* w : root->findChildren<QComboBox*>()) add(w);
}

bool WheelGuard::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::Wheel) return false;
  auto* w = qobject_cast<QWidget*>(watched);
  if (!w || w->hasFocus()) return false;
  // Ignored and filtered: QApplication hands the event on to the parents (the scroll area).
  event->ignore();
  return true;
}

}  // namespace smc::ui
