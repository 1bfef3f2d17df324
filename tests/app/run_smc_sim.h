#pragma once
// Runs the smc-sim executable under test (SMC_SIM_PATH) as a user would, capturing its output.
#include <QProcess>
#include <QString>
#include <QStringList>

struct SimResult {
  int code;  ///< exit code; -1 timeout, -2 crash
  QString out, err;
};

inline SimResult run_smc_sim(const QStringList& args, int timeout_ms = 600000) {
  QProcess p;
  p.start(QStringLiteral(SMC_SIM_PATH), args);
  if (!p.waitForFinished(timeout_ms)) return {-1, {}, QStringLiteral("timeout")};
  return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -2,
          QString::fromUtf8(p.readAllStandardOutput()), QString::fromUtf8(p.readAllStandardError())};
}
