#pragma once
// Wheel events over an unfocused value widget (slider, spin box, combo box) go to its parent
// instead: scrolling a dock that holds them must never change a value. The widgets get
// Qt::StrongFocus (click or Tab, not the wheel); once focused, the wheel works as usual.
// Input: a widget tree. Output: the guard installed on every such widget in it.
#include <QObject>

class QWidget;

namespace smc::ui {

class WheelGuard : public QObject {
  Q_OBJECT
 public:
  using QObject::QObject;
  /// Installs a guard (child of `root`) on every slider, spin box and combo box under `root`.
  static void install(QWidget* root);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
};

}  // namespace smc::ui
