#pragma once
// Driving the workbench's editor as a user types, for the headless UI tests: type_keys() is an entry
// in progress (keystrokes only, the field keeps the focus), type_and_return() a completed one.
#include <QLineEdit>
#include <QTest>

#include "ui/main_window.h"
#include "ui/run_list_model.h"

namespace smc::test {

inline void type_keys(ui::MainWindow& w, const char* key, const QString& text) {
  QLineEdit* e = w.findChild<QLineEdit*>(QString::fromLatin1(key));
  QVERIFY2(e, key);
  e->selectAll();
  QTest::keyClick(e, Qt::Key_Backspace);
  QTest::keyClicks(e, text);
}

inline void type_and_return(ui::MainWindow& w, const char* key, const QString& text) {
  type_keys(w, key, text);
  if (QLineEdit* e = w.findChild<QLineEdit*>(QString::fromLatin1(key))) QTest::keyClick(e, Qt::Key_Return);
}

/// No run under way and the newest run complete.
inline bool settled(ui::MainWindow& w) {
  const auto& rs = w.runs()->runs();
  return !w.running() && (rs.empty() || rs.back()->complete);
}

}  // namespace smc::test
