// The smc-link command line against smc-target over TCP: info, get, set (read-back and refusal),
// run with recording.
#include <QElapsedTimer>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>

#include "hardware/telemetry_recorder.h"
#include "link_fixture.h"

using namespace smc;

namespace {

struct Result {
  int code = -1;
  QString out, err;
};

Result smc_link(const QStringList& args) {
  QProcess p;
  p.start(QStringLiteral(SMC_LINK_EXE), args);
  Result r;
  if (!p.waitForFinished(60000)) {
    p.kill();
    r.err = QStringLiteral("timed out");
    return r;
  }
  r.code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  r.out = QString::fromUtf8(p.readAllStandardOutput());
  r.err = QString::fromUtf8(p.readAllStandardError());
  return r;
}

}  // namespace

class TestSmcLink : public QObject {
  Q_OBJECT
  test::LinkFixture fx{true};
  QString ep;

 private slots:
  void initTestCase() {
    QCOMPARE(fx.start({QStringLiteral("--speed"), QStringLiteral("8")}), QString());
    ep = fx.endpoint().to_string();
  }

  void info_lists_the_channels() {
    const auto r = smc_link({QStringLiteral("info"), ep});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains(QStringLiteral("tick rate 5000 Hz")), qPrintable(r.out));
    QVERIFY(r.out.contains(QStringLiteral("channels  12")));
    QVERIFY(r.out.contains(QStringLiteral("theta_err")));
    // The execution profile: smc-target's wall clock; before any run no cost, no stack figure.
    QVERIFY2(r.out.contains(QStringLiteral("control   5000 Hz")), qPrintable(r.out));
    QVERIFY(r.out.contains(QStringLiteral("overruns  0")));
    QVERIFY(r.out.contains(QStringLiteral("stack     not reported")));
    QVERIFY(r.out.contains(QStringLiteral("dropped   0 telemetry frames")));
  }

  void set_reads_back_and_refuses() {
    auto r = smc_link(
        {QStringLiteral("set"), ep, QStringLiteral("hosm_W=7.5"), QStringLiteral("hosm_lambda=0.2")});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(r.err.contains(QStringLiteral("2 parameters written and read back")), qPrintable(r.err));
    r = smc_link({QStringLiteral("get"), ep, QStringLiteral("hosm_W"), QStringLiteral("hosm_lambda")});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains(QStringLiteral("hosm_W = 7.5")), qPrintable(r.out));
    QVERIFY(r.out.contains(QStringLiteral("hosm_lambda = 0.2")));
    r = smc_link({QStringLiteral("set"), ep, QStringLiteral("hosm_W=1e9")});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains(QStringLiteral("hosm_W")) && r.err.contains(QStringLiteral("nothing sent")),
             qPrintable(r.err));
    r = smc_link({QStringLiteral("get"), ep, QStringLiteral("no_such_key")});
    QCOMPARE(r.code, 2);
    QVERIFY(r.err.contains(QStringLiteral("no_such_key")));
  }

  void run_records_the_paper_run() {
    const QString out = fx.dir() + QStringLiteral("/run");
    const auto r = smc_link(
        {QStringLiteral("run"), ep, QStringLiteral(SMC_PAPER_SCENARIO), QStringLiteral("--out"), out});
    QVERIFY2(r.code == 0, qPrintable(r.err + r.out));
    QVERIFY2(r.out.contains(QStringLiteral("end completed")), qPrintable(r.out));
    QVERIFY(r.out.contains(QStringLiteral("lost frames 0 of 477")));
    QVERIFY(r.out.contains(QStringLiteral("samples 10000 of 10000 (0 missing)")));
    hardware::Recording rec;
    QString err;
    QVERIFY2(hardware::read_recording(out + QStringLiteral("/recording.csv"), rec, err), qPrintable(err));
    QCOMPARE(rec.ticks.size(), std::size_t{10000});
    QCOMPARE(rec.t_s.back(), 9999.0 / 5000.0);
    // After a run `info` has a cost per tick (ns) and a load.
    const auto info = smc_link({QStringLiteral("info"), ep});
    QVERIFY2(info.code == 0, qPrintable(info.err));
    QVERIFY2(info.out.contains(QStringLiteral("control   5000 Hz")) &&
                 info.out.contains(QStringLiteral(" ns a tick")),
             qPrintable(info.out));
    QVERIFY2(info.out.contains(QStringLiteral("load      mean ")) &&
                 !info.out.contains(QStringLiteral("load      mean not")),
             qPrintable(info.out));
  }

  // A target started with --key-file: smc-link with the same key runs (mutual HMAC), with another
  // key or none it is refused, and a target with a key is refused by a host without one.
  void key_file_authenticates() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const auto write_key = [&](const QString& name, char digit) {
      const QString path = dir.filePath(name);
      QFile f(path);
      if (!f.open(QIODevice::WriteOnly)) return QString();
      f.write(QByteArray(64, digit) + "\n");
      f.close();
      f.setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner);
      return path;
    };
    const QString key = write_key(QStringLiteral("a.key"), 'a'),
                  other = write_key(QStringLiteral("b.key"), 'b');
    test::LinkFixture keyed{true};
    QCOMPARE(keyed.start({QStringLiteral("--speed"), QStringLiteral("8"), QStringLiteral("--key-file"), key}),
             QString());
    const QString kep = keyed.endpoint().to_string();
    auto r = smc_link(
        {QStringLiteral("set"), kep, QStringLiteral("hosm_W=7.5"), QStringLiteral("--key-file"), key});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    r = smc_link(
        {QStringLiteral("set"), kep, QStringLiteral("hosm_W=7.5"), QStringLiteral("--key-file"), other});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains(QStringLiteral("authentication failed")), qPrintable(r.err));
    r = smc_link({QStringLiteral("info"), kep});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains(QStringLiteral("requires authentication")), qPrintable(r.err));
    // A host with a key does not trust a target without one.
    r = smc_link({QStringLiteral("info"), ep, QStringLiteral("--key-file"), key});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains(QStringLiteral("the target has no key")), qPrintable(r.err));
    QVERIFY(!keyed.target_stderr().contains(QStringLiteral("aaaa")));
  }

  void lossy_run_ends_and_says_what_is_missing() {
    // Defect 1 of issue 10: on a lossy link (corrupted and dropped bytes, a fixed seed) a run used to
    // hang when its end STATUS was lost, or report "completed", exit 0, with no samples. It must end,
    // exit 3, and its report count the missing samples (nearly all: a 1 KB frame rarely survives).
    test::LinkFixture lossy{true};
    QCOMPARE(lossy.start({QStringLiteral("--speed"), QStringLiteral("8"), QStringLiteral("--corrupt-bytes"),
                          QStringLiteral("0.5"), QStringLiteral("--drop-bytes"), QStringLiteral("0.5"),
                          QStringLiteral("--seed"), QStringLiteral("3")}),
             QString());
    const QString out = lossy.dir() + QStringLiteral("/lossy");
    const auto r =
        smc_link({QStringLiteral("run"), lossy.endpoint().to_string(), QStringLiteral(SMC_PAPER_SCENARIO),
                  QStringLiteral("--out"), out, QStringLiteral("--connect-timeout"), QStringLiteral("50")});
    QVERIFY2(r.code == 3, qPrintable(QStringLiteral("exit %1\n%2%3").arg(r.code).arg(r.err, r.out)));
    QVERIFY2(r.out.startsWith(QStringLiteral("end incomplete: completed with ")), qPrintable(r.out));
    QFile f(out + QStringLiteral("/run.json"));
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QJsonObject j = QJsonDocument::fromJson(f.readAll()).object();
    QCOMPARE(j.value(QStringLiteral("format")).toString(), QStringLiteral("smc-link run report"));
    QCOMPARE(j.value(QStringLiteral("exit_code")).toInt(), 3);
    QVERIFY(j.value(QStringLiteral("end_confirmed")).toBool());
    QVERIFY(!j.value(QStringLiteral("complete")).toBool());
    QCOMPARE(j.value(QStringLiteral("samples_expected")).toInteger(), 10000);
    const auto missing = j.value(QStringLiteral("samples_missing")).toInteger();
    QVERIFY(missing > 0);
    QCOMPARE(missing + j.value(QStringLiteral("samples_received")).toInteger(), 10000);
    // The recording says the same in its end line.
    hardware::Recording rec;
    QString err;
    QVERIFY2(hardware::read_recording(out + QStringLiteral("/recording.csv"), rec, err), qPrintable(err));
    QVERIFY(rec.end.has_value());
    QCOMPARE(static_cast<qint64>(rec.end->samples_missing), missing);
    QCOMPARE(static_cast<qint64>(rec.ticks.size()), 10000 - missing);
  }

  void link_options_are_checked() {
    const auto r =
        smc_link({QStringLiteral("info"), ep, QStringLiteral("--silence-timeout-ms"), QStringLiteral("10")});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains(QStringLiteral("--silence-timeout-ms")), qPrintable(r.err));
    const auto h = smc_link({QStringLiteral("run"), QStringLiteral("--help")});
    QVERIFY(h.out.contains(QStringLiteral("--request-timeout-ms")) &&
            h.out.contains(QStringLiteral("--reconnect")));
  }

  void unreachable_target_fails_cleanly() {
    const auto r = smc_link({QStringLiteral("info"), QStringLiteral("127.0.0.1:1"),
                             QStringLiteral("--connect-timeout"), QStringLiteral("2")});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains(QStringLiteral("disconnected")), qPrintable(r.err));
    const auto bad = smc_link({QStringLiteral("info"), QStringLiteral("host:99999")});
    QCOMPARE(bad.code, 2);
  }
};

QTEST_GUILESS_MAIN(TestSmcLink)
#include "test_smc_link.moc"
