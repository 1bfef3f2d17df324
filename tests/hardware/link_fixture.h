#pragma once
// Test fixture for the host driver against the real virtual target: starts `socat` (a pty pair) or
// nothing (TCP) and `smc-target`, and restarts them. Waiting here uses the processes' own blocking
// waits: this is test code, not the product.
#include <QDir>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QThread>
#include <memory>

#include "hardware/link_endpoint.h"

namespace smc::test {

class LinkFixture {
 public:
  explicit LinkFixture(bool tcp) : tcp_(tcp) {}
  ~LinkFixture() { stop_all(); }

  static bool have_socat() { return !QStandardPaths::findExecutable(QStringLiteral("socat")).isEmpty(); }

  /// Starts the link (pty pair) if needed and the target with extra arguments; empty on success.
  QString start(const QStringList& extra = {}) {
    if (!tcp_ && (!socat_ || socat_->state() != QProcess::Running)) {
      if (QString e = start_socat(); !e.isEmpty()) return e;
    }
    return start_target(extra);
  }
  void kill_target() {
    if (target_) {
      target_->kill();
      target_->waitForFinished(3000);
    }
  }
  void stop_all() {
    kill_target();
    target_.reset();
    if (socat_) {
      socat_->terminate();
      socat_->waitForFinished(3000);
      socat_.reset();
    }
  }
  QProcess* target() const { return target_.get(); }
  QString target_stderr() const { return stderr_; }

  hardware::LinkEndpoint endpoint() const {
    return tcp_ ? hardware::LinkEndpoint::tcp(QStringLiteral("127.0.0.1"), port_)
                : hardware::LinkEndpoint::serial(dir_.filePath(QStringLiteral("host")), 921600);
  }
  QString dir() const { return dir_.path(); }

 private:
  QString start_socat() {
    socat_ = std::make_unique<QProcess>();
    QFile::remove(dir_.filePath(QStringLiteral("host")));
    QFile::remove(dir_.filePath(QStringLiteral("target")));
    socat_->start(QStringLiteral("socat"),
                  {QStringLiteral("pty,raw,echo=0,link=%1").arg(dir_.filePath(QStringLiteral("host"))),
                   QStringLiteral("pty,raw,echo=0,link=%1").arg(dir_.filePath(QStringLiteral("target")))});
    if (!socat_->waitForStarted(5000)) return QStringLiteral("socat did not start");
    for (int i = 0; i < 500; ++i) {
      if (QFile::exists(dir_.filePath(QStringLiteral("host"))) &&
          QFile::exists(dir_.filePath(QStringLiteral("target"))))
        return {};
      QThread::msleep(10);
    }
    return QStringLiteral("socat made no pty pair");
  }

  QString start_target(const QStringList& extra) {
    target_ = std::make_unique<QProcess>();
    QStringList args;
    if (tcp_)
      args << QStringLiteral("--tcp") << QString::number(port_);  // 0 the first time: the target picks
    else
      args << QStringLiteral("--serial") << dir_.filePath(QStringLiteral("target"));
    // --exit-with-parent: a crashed test must not leave a target ticking behind it.
    args << QStringLiteral("--scenario") << QStringLiteral(SMC_PAPER_SCENARIO)
         << QStringLiteral("--exit-with-parent") << extra;
    target_->start(QStringLiteral(SMC_TARGET_EXE), args);
    if (!target_->waitForStarted(5000)) return QStringLiteral("smc-target did not start");
    target_->setReadChannel(QProcess::StandardError);
    stderr_.clear();
    static const QRegularExpression listening(QStringLiteral(R"(listening on [^:\s]+:(\d+))"));
    for (int i = 0; i < 200; ++i) {
      target_->waitForReadyRead(50);
      stderr_ += QString::fromUtf8(target_->readAllStandardError());
      if (tcp_) {
        if (const auto m = listening.match(stderr_); m.hasMatch()) {
          port_ = static_cast<quint16>(m.captured(1).toUInt());
          return {};
        }
      } else if (stderr_.contains(QStringLiteral("ready on"))) {
        return {};
      }
      if (target_->state() != QProcess::Running) return QStringLiteral("smc-target exited: %1").arg(stderr_);
    }
    return QStringLiteral("smc-target never said it was ready: %1").arg(stderr_);
  }

  bool tcp_;
  QTemporaryDir dir_;
  std::unique_ptr<QProcess> socat_;
  std::unique_ptr<QProcess> target_;
  quint16 port_ = 0;
  QString stderr_;
};

}  // namespace smc::test
