// smc-link-bench: sustained telemetry throughput host <- smc-target over a socat pty pair (or TCP),
// with the host's CPU time per second of telemetry. Prints figures; never fails on a figure.
//
//   smc-link-bench [--speeds 4,8,16] [--seconds 5] [--tcp] [--no-record]
// At --speed S the target's 5 kHz control loop runs S times faster than real time, so decimation 1
// gives 5000*S samples/s of 12 float channels.
#include <time.h>

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QThread>
#include <QTimer>
#include <cstdio>
#include <memory>

#include "hardware/target_link.h"
#include "model/scenario_io.h"

using namespace smc;
using namespace smc::hardware;

namespace {

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// utime + stime of another process, from /proc/PID/stat (clock ticks).
double other_cpu_s(qint64 pid) {
  QFile f(QStringLiteral("/proc/%1/stat").arg(pid));
  if (!f.open(QIODevice::ReadOnly)) return -1.0;
  const QByteArray s = f.readAll();
  const auto fields = s.mid(s.lastIndexOf(')') + 2).split(' ');
  if (fields.size() < 13) return -1.0;
  return (fields[11].toDouble() + fields[12].toDouble()) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

struct Result {
  double speed = 0, wall_s = 0, samples = 0, lost = 0, crc = 0, host_cpu_s = 0, target_cpu_s = 0;
  bool ok = false;
  QString error;
};

class Bench : public QObject {
 public:
  Bench(QStringList speeds, double seconds, bool tcp, bool record)
      : speeds_(std::move(speeds)), seconds_(seconds), tcp_(tcp), record_(record) {}

  void start() {
    QTimer::singleShot(0, this, [this] { next(); });
  }

 private:
  void next() {
    cleanup();
    if (index_ >= speeds_.size()) {
      report();
      QCoreApplication::exit(0);
      return;
    }
    const double speed = speeds_[index_++].toDouble();
    cur_ = Result{};
    cur_.speed = speed;
    if (QString e = launch(speed); !e.isEmpty()) {
      cur_.error = e;
      results_.push_back(cur_);
      next();
      return;
    }
    link_ = std::make_unique<TargetLink>();
    connect(link_.get(), &TargetLink::state_changed, this, [this](LinkState s, const QString& why) {
      if (s == LinkState::ready && !started_) {
        started_ = true;
        RunRequest r;
        r.controller = scenario_.controller;
        r.reference = scenario_.reference;
        if (record_) r.recording_path = dir_->filePath(QStringLiteral("recording.csv"));
        link_->start_run(r);
      } else if (s == LinkState::disconnected) {
        fail(QStringLiteral("link down: %1").arg(why));
      }
    });
    connect(link_.get(), &TargetLink::run_started, this, [this] {
      wall_.start();
      cpu0_ = process_cpu_s();
      tcpu0_ = other_cpu_s(target_->processId());
    });
    connect(link_.get(), &TargetLink::run_finished, this, [this](const RunSummary& s) {
      cur_.wall_s = static_cast<double>(wall_.nsecsElapsed()) * 1e-9;
      cur_.host_cpu_s = process_cpu_s() - cpu0_;
      cur_.target_cpu_s = other_cpu_s(target_->processId()) - tcpu0_;
      cur_.samples = static_cast<double>(s.samples);
      cur_.lost = static_cast<double>(link_->counters().lost_frames);
      cur_.crc = static_cast<double>(link_->counters().crc_errors + link_->counters().length_errors);
      cur_.ok = s.end == QStringLiteral("completed");
      if (!cur_.ok) cur_.error = s.end;
      results_.push_back(cur_);
      QTimer::singleShot(0, this, [this] { next(); });
    });
    started_ = false;
    LinkOptions o;
    o.silence_timeout_ms = 500;
    link_->connect_to(endpoint_, o);
  }

  void fail(const QString& why) {
    if (!link_) return;
    cur_.error = why;
    results_.push_back(cur_);
    QTimer::singleShot(0, this, [this] { next(); });
    link_->disconnect();  // no more signals from this link
  }

  QString launch(double speed) {
    dir_ = std::make_unique<QTemporaryDir>();
    model::Scenario s = model::paper_scenario();
    s.sim.duration_s = seconds_ * speed;  // seconds_ of wall time at this speed
    scenario_ = s;
    const QString scen = dir_->filePath(QStringLiteral("bench.json"));
    QFile f(scen);
    if (!f.open(QIODevice::WriteOnly)) return QStringLiteral("cannot write %1").arg(scen);
    f.write(QByteArray::fromStdString(model::scenario_to_json(s)));
    f.close();
    QStringList args{QStringLiteral("--scenario"), scen, QStringLiteral("--speed"), QString::number(speed),
                     QStringLiteral("--exit-with-parent")};
    if (tcp_) {
      args << QStringLiteral("--tcp") << QStringLiteral("0");
    } else {
      socat_ = std::make_unique<QProcess>();
      socat_->start(QStringLiteral("socat"),
                    {QStringLiteral("pty,raw,echo=0,link=%1").arg(dir_->filePath(QStringLiteral("host"))),
                     QStringLiteral("pty,raw,echo=0,link=%1").arg(dir_->filePath(QStringLiteral("target")))});
      if (!socat_->waitForStarted(5000))
        return QStringLiteral("socat did not start (install it: apt-get install socat)");
      for (int i = 0; i < 500 && !QFile::exists(dir_->filePath(QStringLiteral("target"))); ++i)
        QThread::msleep(10);
      args << QStringLiteral("--serial") << dir_->filePath(QStringLiteral("target"));
      endpoint_ = LinkEndpoint::serial(dir_->filePath(QStringLiteral("host")));
    }
    target_ = std::make_unique<QProcess>();
    target_->start(QCoreApplication::applicationDirPath() + QStringLiteral("/smc-target"), args);
    if (!target_->waitForStarted(5000)) return QStringLiteral("smc-target did not start");
    QString err;
    static const QRegularExpression port_re(QStringLiteral(R"(listening on [^:\s]+:(\d+))"));
    for (int i = 0; i < 200; ++i) {
      target_->waitForReadyRead(50);
      err += QString::fromUtf8(target_->readAllStandardError());
      if (tcp_) {
        if (const auto m = port_re.match(err); m.hasMatch()) {
          endpoint_ =
              LinkEndpoint::tcp(QStringLiteral("127.0.0.1"), static_cast<quint16>(m.captured(1).toUInt()));
          return {};
        }
      } else if (err.contains(QStringLiteral("ready on"))) {
        return {};
      }
    }
    return QStringLiteral("smc-target did not become ready: %1").arg(err);
  }

  void cleanup() {
    if (link_) {
      link_->disconnect(this);
      link_.reset();
    }
    for (auto* p : {target_.get(), socat_.get()})
      if (p) {
        p->terminate();
        if (!p->waitForFinished(2000)) p->kill();
      }
    target_.reset();
    socat_.reset();
    dir_.reset();
  }

  void report() const {
    std::printf("telemetry over %s, 12 float channels, decimation 1, recording %s\n",
                tcp_ ? "TCP loopback" : "a socat pty pair", record_ ? "on" : "off");
    std::printf(
        "| speed | offered samples/s | received samples/s | samples | lost frames | CRC/length errors | host "
        "CPU ms per s | target CPU ms per s |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (const auto& r : results_) {
      if (!r.error.isEmpty()) {
        std::printf("| %gx | %.0f | failed: %s | | | | | |\n", r.speed, 5000 * r.speed, qPrintable(r.error));
        continue;
      }
      std::printf("| %gx | %.0f | %.0f | %.0f | %.0f | %.0f | %.1f | %.1f |\n", r.speed, 5000 * r.speed,
                  r.samples / r.wall_s, r.samples, r.lost, r.crc, 1000 * r.host_cpu_s / r.wall_s,
                  1000 * r.target_cpu_s / r.wall_s);
    }
  }

  QStringList speeds_;
  double seconds_;
  bool tcp_, record_;
  int index_ = 0;
  Result cur_;
  std::vector<Result> results_;
  std::unique_ptr<QTemporaryDir> dir_;
  std::unique_ptr<QProcess> socat_, target_;
  std::unique_ptr<TargetLink> link_;
  LinkEndpoint endpoint_;
  model::Scenario scenario_;
  bool started_ = false;
  QElapsedTimer wall_;
  double cpu0_ = 0, tcpu0_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  QStringList speeds{QStringLiteral("4"), QStringLiteral("8"), QStringLiteral("16")};
  double seconds = 5.0;
  bool tcp = false, record = true;
  const QStringList a = app.arguments();
  for (qsizetype i = 1; i < a.size(); ++i) {
    if (a[i] == QStringLiteral("--speeds") && i + 1 < a.size())
      speeds = a[++i].split(',');
    else if (a[i] == QStringLiteral("--seconds") && i + 1 < a.size())
      seconds = a[++i].toDouble();
    else if (a[i] == QStringLiteral("--tcp"))
      tcp = true;
    else if (a[i] == QStringLiteral("--no-record"))
      record = false;
    else {
      std::fprintf(stderr, "usage: smc-link-bench [--speeds 4,8,16] [--seconds 5] [--tcp] [--no-record]\n");
      return 2;
    }
  }
  if (!(seconds > 0.0 && seconds <= 600.0)) {
    std::fprintf(stderr, "smc-link-bench: --seconds must be in (0, 600]\n");
    return 2;
  }
  Bench bench(speeds, seconds, tcp, record);
  bench.start();
  return app.exec();
}
