#pragma once
// scripts/qemu-target as a child process of a test: the firmware on the emulated mps2-an386 board,
// a free port, --exit-with-parent (QEMU never outlives the test).
#include <QProcess>
#include <QRegularExpression>
#include <QString>
#include <QStringList>

#include "smc_target_client.h"

namespace smc_target_test {

// scripts/qemu-target with the firmware, a free port and --exit-with-parent.
struct QemuTarget {
  QProcess proc;
  QString err;
  Clock::time_point started;
  // Starts it (with further script options, then firmware options) and waits for the ready line;
  // returns "127.0.0.1:PORT" or "".
  QString start(const QStringList& firmware_args = {}, const QStringList& script_args = {}) {
    QStringList args = QStringList{"--elf", SMC_FIRMWARE_ELF, "--port", "0", "--exit-with-parent"}
                       << script_args;
    if (!firmware_args.isEmpty()) args << "--" << firmware_args;
    started = Clock::now();
    proc.start(QStringLiteral(SMC_QEMU_TARGET_SCRIPT), args);
    if (!proc.waitForStarted(5000)) return {};
    static const QRegularExpression ready(R"(qemu-target: listening on (\S+))");
    while (ms_since(started) < 10000) {
      proc.waitForReadyRead(50);
      err += QString::fromUtf8(proc.readAllStandardError());
      if (const auto m = ready.match(err); m.hasMatch()) return m.captured(1);
      if (proc.state() == QProcess::NotRunning) return {};
    }
    return {};
  }
  void drain() { err += QString::fromUtf8(proc.readAllStandardError()); }
  ~QemuTarget() {
    if (proc.state() != QProcess::NotRunning) {
      proc.terminate();
      if (!proc.waitForFinished(5000)) {
        proc.kill();
        proc.waitForFinished(2000);
      }
    }
  }
};

}  // namespace smc_target_test
