// smc-workbench's command line as a user types it (issue 13, defect 1): "--session FILE" in two words
// reaches the application (QGuiApplication takes it for X11 session management otherwise, so a
// missing file went unnoticed with exit code 0), and --help / --version work without any display.
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>

namespace {

struct Result {
  int code;  ///< -1 timeout, -2 crash
  QString out, err;
};

Result run(const QStringList& args, const QProcessEnvironment& env) {
  QProcess p;
  p.setProcessEnvironment(env);
  p.start(QStringLiteral(SMC_WORKBENCH_PATH), args);
  if (!p.waitForFinished(120000)) return {-1, {}, QStringLiteral("timeout")};
  return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -2,
          QString::fromUtf8(p.readAllStandardOutput()), QString::fromUtf8(p.readAllStandardError())};
}

// The platform the suite runs on: offscreen, or xcb when run as test_workbench_cli_xvfb (Xvfb).
QProcessEnvironment offscreen() {
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  if (env.value(QStringLiteral("QT_QPA_PLATFORM")).isEmpty())
    env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
  return env;
}

// A session holding the paper scenario.
QString write_session(const QTemporaryDir& dir, const QString& name) {
  QFile paper(QStringLiteral(SMC_PAPER_SCENARIO));
  if (!paper.open(QIODevice::ReadOnly)) qFatal("cannot read %s", SMC_PAPER_SCENARIO);
  const QString path = dir.filePath(name);
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly)) qFatal("cannot write %s", qPrintable(path));
  f.write(R"({"format":"smc-workbench-session","version":1,"scenario":)" + paper.readAll() + "}");
  return path;
}

QProcessEnvironment no_display() {
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  for (const char* var : {"QT_QPA_PLATFORM", "DISPLAY", "WAYLAND_DISPLAY"})
    env.remove(QString::fromLatin1(var));
  return env;
}

}  // namespace

class TestWorkbenchCli : public QObject {
  Q_OBJECT
 private slots:
  void session_in_two_words_reaches_the_application() {
    QTemporaryDir dir;
    const QString missing = dir.filePath(QStringLiteral("nowhere.smcsession"));
    for (const QString& flag : {QStringLiteral("--session"), QStringLiteral("-session")}) {
      const Result r = run({flag, missing, QStringLiteral("--quit")}, offscreen());
      QCOMPARE(r.code, 2);
      QVERIFY2(r.err.contains(QStringLiteral("nowhere.smcsession")), qPrintable(r.err));
    }
    // A corrupt file: refused by name, exit 2.
    const QString corrupt = dir.filePath(QStringLiteral("corrupt.smcsession"));
    QFile f(corrupt);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(R"({"format":"smc-workbench-session","version":1,"scenario":)");
    f.close();
    const Result r = run({QStringLiteral("--session"), corrupt, QStringLiteral("--quit")}, offscreen());
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains(QStringLiteral("smc-workbench: error:")), qPrintable(r.err));
  }

  void a_valid_session_in_two_words_opens() {
    QTemporaryDir dir;
    const QString path = write_session(dir, QStringLiteral("ok.smcsession"));
    const Result r = run({QStringLiteral("--session"), path, QStringLiteral("--quit")}, offscreen());
    QVERIFY2(r.code == 0, qPrintable(r.err));
  }

  // The smoke set a user's desktop runs: start with a session, run, export, screenshot, quit.
  void start_run_export_quit_with_a_session() {
    QTemporaryDir dir;
    const QString path = write_session(dir, QStringLiteral("paper.smcsession"));
    const QString out = dir.filePath(QStringLiteral("export"));
    const QString shot = dir.filePath(QStringLiteral("shot.png"));
    const Result r =
        run({QStringLiteral("--session"), path, QStringLiteral("--run"), QStringLiteral("--export"), out,
             QStringLiteral("--screenshot"), shot, QStringLiteral("--quit")},
            offscreen());
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY(QFile::exists(shot));
    QVERIFY(QFileInfo(shot).size() > 10000);
    QVERIFY2(!QDir(out).entryList(QDir::Files).isEmpty(), "nothing exported");
  }

  // --sweep PRESET: the preset runs in the Sweep dock, its summary on stdout, then the screenshot.
  void a_sweep_preset_runs_and_quits() {
    QTemporaryDir dir;
    const QString shot = dir.filePath(QStringLiteral("sweep.png"));
    const Result r = run({QStringLiteral("--sweep"), QStringLiteral("fig11-rho"),
                          QStringLiteral("--screenshot"), shot, QStringLiteral("--quit")},
                         offscreen());
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains(QStringLiteral("complete, 10 of 10 points")), qPrintable(r.out));
    QVERIFY(QFile::exists(shot));
    const Result bad = run(
        {QStringLiteral("--sweep"), QStringLiteral("no-such-preset"), QStringLiteral("--quit")}, offscreen());
    QCOMPARE(bad.code, 2);
    QVERIFY2(bad.err.contains(QStringLiteral("no-such-preset")), qPrintable(bad.err));
  }

  // --identify DIR: the Identify dock runs on the folder; a folder that is not one is named, exit 2.
  void identify_names_a_bad_folder() {
    QTemporaryDir dir;
    const QString nowhere = dir.filePath(QStringLiteral("nowhere"));
    const Result r = run({QStringLiteral("--identify"), nowhere, QStringLiteral("--quit")}, offscreen());
    QVERIFY2(r.code == 2, qPrintable(QStringLiteral("exit %1: %2").arg(r.code).arg(r.err)));
    QVERIFY2(r.err.contains(nowhere + QStringLiteral("' is not a folder")), qPrintable(r.err));
  }

  void help_and_version_need_no_display() {
    const Result help = run({QStringLiteral("--help")}, no_display());
    QCOMPARE(help.code, 0);
    QVERIFY2(help.out.contains(QStringLiteral("--session <FILE>")), qPrintable(help.out + help.err));
    const Result version = run({QStringLiteral("--version")}, no_display());
    QCOMPARE(version.code, 0);
    QVERIFY2(version.out.contains(QStringLiteral(SMC_VERSION)), qPrintable(version.out + version.err));
  }

  void no_display_is_said_not_aborted() {
    const Result r = run({QStringLiteral("--quit")}, no_display());
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains(QStringLiteral("no display")), qPrintable(r.err));
  }
};

QTEST_GUILESS_MAIN(TestWorkbenchCli)
#include "test_workbench_cli.moc"
