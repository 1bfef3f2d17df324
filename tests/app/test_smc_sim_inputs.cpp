// Hostile inputs and killed runs, through the real binaries (issue 10, defects 2, 8 and 9): a bad
// file is refused with exit code 2 and a message naming the key, never an abort (exit -2 below), by
// smc-sim and by every other binary that reads scenarios; a killed run leaves a report that says so.
#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>

#include "run_smc_sim.h"

namespace {

const QByteArray kHead = R"({"format":"smc-workbench-scenario","version":2)";

// Every reproducer of the issue, with what its message must name.
struct BadFile {
  const char* name;
  QByteArray text;
  const char* must_say;
};

QList<BadFile> bad_files() {
  return {
      {"overflow", kHead + R"(,"gains":{"hosm_W":1e309}})", "gains.hosm_W: the number 1e309"},
      {"v1-load-number", R"({"format":"smc-workbench-scenario","version":1,"condition":"nominal","load":5})",
       "load must be an object"},
      {"v1-load-array", R"({"format":"smc-workbench-scenario","version":1,"condition":"nominal","load":[1]})",
       "load must be an object"},
      {"version-wraps", R"({"format":"smc-workbench-scenario","version":4294967298})",
       "version 4294967298 is newer"},
      {"duplicate", kHead + R"(,"gains":{"hosm_W":8,"hosm_W":9}})", "duplicate key gains.hosm_W"},
      {"table-huge-theta",
       kHead + R"(,"reference":{"ref_kind":"table"},"reference_table":[[0,0],[1,1e308],[2,-1e308]]})",
       "theta [rad] 1e+308 is outside"},
      {"table-tiny-step",
       kHead + R"(,"reference":{"ref_kind":"table"},"reference_table":[[0,0],[1e-300,1],[1,1]]})",
       "shorter than the minimum 1e-06 s"},
      {"short-run", kHead + R"(,"sim":{"duration_s":1e-9}})", "a run needs at least 100"},
      {"sparse-output", kHead + R"(,"sim":{"output_divider":1000000}})",
       "sim.output_divider must be at most 100"},
      // Defect 10: size limits (a 3 600 s run was allowed; a 10 MB name hung the workbench).
      {"long-run", kHead + R"(,"sim":{"duration_s":601}})", "sim.duration_s (T_run) = 601 is above"},
      {"too-many-samples",
       kHead + R"(,"drive":{"f_current_Hz":100000,"position_divider":1},"sim":{"duration_s":31}})",
       "too many output samples: 3.1e+06, a run may produce at most 3e+06"},
      {"long-name", kHead + R"(,"name":")" + QByteArray(201, 'n') + R"("})",
       "name is 201 bytes long; at most 200"},
  };
}

QString write(const QTemporaryDir& dir, const QString& name, const QByteArray& text) {
  const QString path = dir.filePath(name);
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly) || f.write(text) != text.size())
    qFatal("cannot write %s", qPrintable(path));
  return path;
}

SimResult run_exe(const QString& exe, const QStringList& args) {
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
  p.setProcessEnvironment(env);
  p.start(exe, args);
  if (!p.waitForFinished(60000)) return {-1, {}, QStringLiteral("timeout")};
  return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -2,
          QString::fromUtf8(p.readAllStandardOutput()), QString::fromUtf8(p.readAllStandardError())};
}

QJsonObject read_json(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QJsonDocument::fromJson(f.readAll()).object();
}

}  // namespace

class TestSmcSimInputs : public QObject {
  Q_OBJECT
 private slots:
  void everyReproducerIsRefusedByName_data() {
    QTest::addColumn<QByteArray>("text");
    QTest::addColumn<QString>("must_say");
    for (const auto& b : bad_files()) QTest::newRow(b.name) << b.text << QString(b.must_say);
  }
  void everyReproducerIsRefusedByName() {
    QFETCH(QByteArray, text);
    QFETCH(QString, must_say);
    QTemporaryDir dir;
    const QString path = write(dir, "bad.json", text);
    const auto r = run_smc_sim({"run", path, "--out", dir.filePath("out")});
    QVERIFY2(r.code == 2, qPrintable(QString("exit %1, %2").arg(r.code).arg(r.err)));
    QVERIFY2(r.err.contains(path) && r.err.contains(must_say), qPrintable(r.err));
    QVERIFY(!QFile::exists(dir.filePath("out/run.json")));
  }

  void aDirectoryIsNamedAsSuch() {
    QTemporaryDir dir;
    const auto r = run_smc_sim({"run", dir.path(), "--out", dir.filePath("o")});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("is a directory") && !r.err.contains("end of input"), qPrintable(r.err));
  }

  void setTakesDecimalNumbersOnly() {
    QTemporaryDir dir;
    const auto hex = run_smc_sim({"run", "paper", "--set", "hosm_W=0x10", "--out", dir.filePath("o")});
    QCOMPARE(hex.code, 2);
    QVERIFY2(hex.err.contains("gains.hosm_W must be a number (decimal") && hex.err.contains("'0x10'"),
             qPrintable(hex.err));
    const auto sparse =
        run_smc_sim({"run", "paper", "--set", "sim.output_divider=1000000", "--out", dir.filePath("o")});
    QCOMPARE(sparse.code, 2);
    QVERIFY2(sparse.err.contains("sim.output_divider"), qPrintable(sparse.err));
    const auto shortest =
        run_smc_sim({"run", "paper", "--set", "sim.duration_s=1e-9", "--out", dir.filePath("o")});
    QCOMPARE(shortest.code, 2);
    QVERIFY2(shortest.err.contains("sim.duration_s"), qPrintable(shortest.err));
  }

  // Defect 10: a run whose samples cannot fit on the output's file system is refused before it
  // writes anything (a 600 s run writes about 1 GB). Needs a small file system: a 1 MiB tmpfs.
  void aRunThatCannotFitIsRefused() {
    QTemporaryDir dir;
    const QString mnt = dir.filePath("small");
    QVERIFY(QDir().mkpath(mnt));
    QProcess mount;
    mount.start("mount", {"-t", "tmpfs", "-o", "size=1m", "tmpfs", mnt});
    if (!mount.waitForFinished(10000) || mount.exitStatus() != QProcess::NormalExit || mount.exitCode() != 0)
      QSKIP("cannot mount a small tmpfs here (needs root)");
    // The paper run writes about 3 MB of samples.
    const auto r = run_smc_sim({"run", "paper", "--out", mnt + "/out"});
    QProcess::execute("umount", {mnt});
    QVERIFY2(r.code == 1, qPrintable(QString("exit %1, %2").arg(r.code).arg(r.err)));
    QVERIFY2(r.err.contains("not enough free space in '" + mnt + "/out'") && r.err.contains("10000 samples"),
             qPrintable(r.err));
  }

  void otherBinariesRefuseTooNotAbort() {
    QTemporaryDir dir;
    const QString overflow = write(dir, "overflow.json", bad_files()[0].text);
    const QString v1 = write(dir, "v1.json", bad_files()[1].text);
    const auto target = run_exe(SMC_TARGET_PATH, {"--tcp", "0", "--scenario", overflow});
    QVERIFY2(target.code == 2 && target.err.contains("gains.hosm_W"), qPrintable(target.err));
    const auto link = run_exe(SMC_LINK_PATH, {"run", "127.0.0.1:1", v1, "--out", dir.filePath("l")});
    QVERIFY2(link.code == 2 && link.err.contains("load must be an object"), qPrintable(link.err));
    const auto gui = run_exe(SMC_WORKBENCH_PATH, {"--scenario", overflow, "--quit"});
    QVERIFY2(gui.code == 2 && gui.err.contains("gains.hosm_W"), qPrintable(gui.err));
    // A session embedding the version-1 reproducer.
    const QString session =
        write(dir, "s.smcsession",
              R"({"format":"smc-workbench-session","version":1,"scenario":)" + bad_files()[1].text + "}");
    // "--session=FILE": QGuiApplication takes "--session FILE" for itself (X11 session management).
    const auto s = run_exe(SMC_WORKBENCH_PATH, {"--session=" + session, "--quit"});
    QVERIFY2(s.code == 2 && s.err.contains("scenario: load must be an object"), qPrintable(s.err));
  }

  void aKilledRunLeavesNoStaleReport() {
    QTemporaryDir dir;
    const QString out = dir.filePath("run");
    // A finished run first: its report says so.
    const auto done = run_smc_sim({"run", "paper", "--set", "sim.duration_s=0.1", "--out", out});
    QVERIFY2(done.code == 0, qPrintable(done.err));
    QCOMPARE(read_json(out + "/run.json")["status"].toString(), QStringLiteral("finished"));
    QVERIFY(QFile::remove(out + "/samples.csv"));

    // The same folder, a long run killed while it writes samples: the old report must not survive.
    QProcess p;
    p.start(QStringLiteral(SMC_SIM_PATH), {"run", "paper", "--set", "sim.duration_s=600", "--out", out});
    QVERIFY(p.waitForStarted());
    QFile samples(out + "/samples.csv");
    for (int i = 0; i < 2000 && samples.size() < 100000; ++i) QThread::msleep(10);
    QVERIFY2(samples.size() >= 100000, "the run wrote no samples within 20 s");
    p.kill();  // SIGKILL: nothing of the program runs after it
    QVERIFY(p.waitForFinished());
    const QJsonObject rep = read_json(out + "/run.json");
    QCOMPARE(rep["status"].toString(), QStringLiteral("in_progress"));
    QVERIFY(!rep.contains("metrics") && !rep.contains("outcome"));
    QCOMPARE(rep["scenario"].toObject()["sim"].toObject()["duration_s"].toDouble(), 600.0);
    QVERIFY(!QFile::exists(out + "/run.json.tmp"));
  }
};

QTEST_GUILESS_MAIN(TestSmcSimInputs)
#include "test_smc_sim_inputs.moc"
