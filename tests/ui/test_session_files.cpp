// Hostile session files (issue 10, defect 2): each is refused with a message naming the key and what
// is allowed; none aborts. The scenario reproducers reach the scenario reader through a session too.
#include <QFile>
#include <QTemporaryDir>
#include <QTest>

#include "ui/session_io.h"

using namespace smc;
using namespace smc::ui;

namespace {

const QByteArray kHead = R"({"format":"smc-workbench-session","version":1)";
const QByteArray kScenario = R"("scenario":{"format":"smc-workbench-scenario","version":2})";

// The refusal of `bytes` ("" if it loaded).
QString refusal(const QByteArray& bytes) {
  const auto r = session_from_bytes(bytes);
  const auto* e = std::get_if<QString>(&r);
  return e ? *e : QString();
}

QByteArray with_run(const QByteArray& run) {
  return kHead + "," + kScenario + R"(,"runs":[)" + run + "]}";
}

}  // namespace

class TestSessionFiles : public QObject {
  Q_OBJECT
 private slots:
  void aValidSessionLoads() {
    QCOMPARE(refusal(kHead + "," + kScenario + "}"), QString());
    // Columns must all be there (as before).
    QVERIFY(refusal(with_run(R"({"name":"a",)" + kScenario + R"(,"data":{"t":[0],"theta_ref":[0]}})"))
                .contains("data column"));
  }

  void scenarioReproducersThroughASession() {
    const QByteArray v1 =
        R"("scenario":{"format":"smc-workbench-scenario","version":1,"condition":"nominal","load":5})";
    const QString e = refusal(kHead + "," + v1 + "}");
    QVERIFY2(e.contains("scenario: load must be an object"), qPrintable(e));
    const QString run = refusal(with_run(R"({"name":"r",)" + v1 + "}"));
    QVERIFY2(run.contains("runs[0]: load must be an object"), qPrintable(run));
    const QString big = refusal(
        kHead + R"(,"scenario":{"format":"smc-workbench-scenario","version":2,"gains":{"hosm_W":1e309}}})");
    QVERIFY2(big.contains("scenario.gains.hosm_W: the number 1e309"), qPrintable(big));
  }

  void duplicateKeysAreNamed() {
    const QString e = refusal(kHead + R"(,"version":1,)" + kScenario + "}");
    QVERIFY2(e.contains("duplicate key version"), qPrintable(e));
    const QString inner = refusal(with_run(R"({"name":"a","name":"b",)" + kScenario + "}"));
    QVERIFY2(inner.contains("duplicate key runs[0].name"), qPrintable(inner));
  }

  void wrongTypesAreNamed() {
    QVERIFY(refusal(kHead + "," + kScenario + R"(,"runs":{}})").contains("runs must be an array"));
    QVERIFY(refusal(kHead + "," + kScenario + R"(,"runs":[5]})").contains("runs[0] must be an object"));
    QVERIFY(refusal(with_run(R"({"name":5,)" + kScenario + "}")).contains("runs[0].name must be a string"));
    QVERIFY(refusal(with_run(R"({"visible":"yes",)" + kScenario + "}")).contains("runs[0].visible must be"));
    QVERIFY(refusal(with_run(R"({"data":[1],)" + kScenario + "}")).contains("runs[0].data must be"));
    QVERIFY(
        refusal(kHead + "," + kScenario + R"(,"view":{"tab":1e9}})").contains("view.tab must be an integer"));
    QVERIFY(refusal(kHead + "," + kScenario + R"(,"view":{"t_lo_s":"x"}})").contains("view.t_lo_s must be"));
    // 2^32 + 2 must not wrap to a valid version.
    const QString v = refusal(R"({"format":"smc-workbench-session","version":4294967298})");
    QVERIFY2(v.contains("version\" must be an integer 1 to 1") || v.contains("newer version"), qPrintable(v));
  }

  void flagsOutOfRangeAreRefused() {
    // flags converted to uint32 from any double: 1e300 or -1 was undefined behaviour.
    QByteArray columns;
    for (const auto& c : model::kSampleColumns) columns += "\"" + QByteArray(c.name) + "\":[0],";
    for (const char* flags : {"-1", "1e300", "0.5", "4294967296"}) {
      const QString e = refusal(with_run(R"({"name":"a",)" + kScenario + R"(,"data":{)" + columns +
                                         R"("flags":[)" + flags + "]}}"));
      QVERIFY2(e.contains("runs[0]: data column 'flags'") && e.contains("0 to 4294967295"),
               qPrintable(QString(flags) + ": " + e));
    }
    QCOMPARE(refusal(with_run(R"({"name":"a",)" + kScenario + R"(,"data":{)" + columns +
                              R"("flags":[4294967295]}})")),
             QString());
  }

  // Defect 10: strings and sizes from a file are bounded before they are kept (a 10 MB run name hung
  // the workbench; a 500 MB session took 1.5 GB).
  void longStringsAreRefused() {
    const QString name = refusal(with_run(R"({"name":")" + QByteArray(201, 'n') + R"(",)" + kScenario + "}"));
    QVERIFY2(name.contains("runs[0].name is 201 characters long; at most 200"), qPrintable(name));
    QCOMPARE(refusal(with_run(R"({"name":")" + QByteArray(200, 'n') + R"(",)" + kScenario + "}")), QString());
    const QString end =
        refusal(with_run(R"({"name":"a","end":")" + QByteArray(1001, 'e') + R"(",)" + kScenario + "}"));
    QVERIFY2(end.contains("runs[0].end is 1001 characters long; at most 1000"), qPrintable(end));
    const QString sc =
        refusal(kHead + R"(,"scenario":{"format":"smc-workbench-scenario","version":2,"name":")" +
                QByteArray(201, 'n') + R"("}})");
    QVERIFY2(sc.contains("name is 201 bytes long; at most 200"), qPrintable(sc));
  }

  void anOversizedFileIsRefusedBeforeReading() {
    QTemporaryDir dir;
    const QString path = dir.filePath("big.smcsession");
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    QVERIFY(f.write(kHead + "," + kScenario + "}") > 0);
    QVERIFY(f.resize(kMaxSessionFileBytes + 1));  // sparse: nothing is written past the JSON
    f.close();
    const auto r = load_session_file(path);
    const auto* e = std::get_if<QString>(&r);
    QVERIFY(e);
    QVERIFY2(e->contains("a session file may be at most 134217728 bytes"), qPrintable(*e));
  }

  void syntaxErrorsStillSayTruncated() {
    const QString e = refusal(kHead + ",");
    QVERIFY2(e.contains("truncated or corrupt") && e.contains("end of input"), qPrintable(e));
  }
};

QTEST_GUILESS_MAIN(TestSessionFiles)
#include "test_session_files.moc"
