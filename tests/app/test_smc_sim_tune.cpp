// `smc-sim tune` as a user runs it: DIR/tune.json and DIR/history.csv, progress on stderr, the tuned
// gains beside the scenario's with the eq. 8 check on stdout; the same files with 1 or 2 jobs; a bad
// spec named on stderr with exit code 2; `smc-sim schema --tune`.
#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QTest>

#include "run_smc_sim.h"

namespace {

// A scenario file beside the spec (a relative "scenario" is looked up there), two gains, short runs.
const char* kSpec = R"({
  "format": "smc-workbench-tune", "version": 1, "name": "cli-test",
  "scenario": "base.json", "set": ["sim.duration_s=0.4"], "controller": "hosm",
  "gains": [{"key": "hosm_W", "min": 1, "max": 100, "scale": "log"},
            {"key": "hosm_lambda", "min": 0.01, "max": 10, "scale": "log"}],
  "cost": {"terms": [{"metric": "theta_err_max_rad", "weight": 50},
                     {"metric": "chattering_tv_A_per_s", "weight": 0.01}], "current_cap_A": 6},
  "optimizer": {"max_evaluations": 30, "polish_evaluations": 6}
})";

QByteArray read(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

void write(const QString& path, const QByteArray& text) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly));
  f.write(text);
}

}  // namespace

class TestSmcSimTune : public QObject {
  Q_OBJECT
 private slots:
  void tune_writes_its_files_and_report() {
    QTemporaryDir dir;
    write(dir.filePath("base.json"), read(SMC_SCENARIOS_DIR "/paper.json"));
    write(dir.filePath("spec.json"), kSpec);
    const auto r =
        run_smc_sim({"tune", dir.filePath("spec.json"), "--out", dir.filePath("out1"), "--jobs", "1"});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(r.err.contains("evaluations, best cost"), qPrintable(r.err));
    QVERIFY2(r.out.contains("tuned hosm gains") && r.out.contains("hosm_lambda"), qPrintable(r.out));
    QVERIFY2(r.out.contains("chattering_tv_A_per_s") && r.out.contains("eq. 8"), qPrintable(r.out));

    const auto doc = QJsonDocument::fromJson(read(dir.filePath("out1/tune.json"))).object();
    QCOMPARE(doc["format"].toString(), QString("smc-workbench-tune-result"));
    const double best = doc["best"].toObject()["cost"].toDouble();
    const double start = doc["start"].toObject()["cost"].toDouble();
    QVERIFY2(best < start, qPrintable(QString("%1 vs %2").arg(best).arg(start)));
    QVERIFY(doc["best"].toObject()["gains"].toObject().contains("hosm_W"));
    QVERIFY(doc["wall_time_s"].toDouble() > 0);
    const int evaluations = doc["counts"].toObject()["evaluations"].toInt();
    QVERIFY(evaluations > 1 && evaluations <= 1 + 30 + 6);

    const auto csv = QString::fromUtf8(read(dir.filePath("out1/history.csv"))).trimmed().split('\n');
    QCOMPARE(csv.front(), QString("evaluation,phase,cost,hosm_W,hosm_lambda"));
    QCOMPARE(csv.size(), evaluations + 1);
    QVERIFY(csv[1].startsWith("0,start,"));

    // Two jobs: the same evaluations, byte for byte.
    const auto r2 =
        run_smc_sim({"tune", dir.filePath("spec.json"), "--out", dir.filePath("out2"), "--jobs", "2"});
    QVERIFY2(r2.code == 0, qPrintable(r2.err));
    QCOMPARE(read(dir.filePath("out2/history.csv")), read(dir.filePath("out1/history.csv")));
  }

  void bad_spec_is_named() {
    QTemporaryDir dir;
    QByteArray spec(kSpec);
    spec.replace("\"hosm_lambda\"", "\"sgn_k_A\"");
    write(dir.filePath("spec.json"), spec);
    write(dir.filePath("base.json"), read(SMC_SCENARIOS_DIR "/paper.json"));
    const auto r = run_smc_sim({"tune", dir.filePath("spec.json"), "--out", dir.filePath("out")});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("gains[1].key") && r.err.contains("spec.json"), qPrintable(r.err));
    QVERIFY(!QFile::exists(dir.filePath("out/tune.json")));
    const auto missing = run_smc_sim({"tune", dir.filePath("none.json"), "--out", dir.filePath("out")});
    QCOMPARE(missing.code, 2);
    QVERIFY2(missing.err.contains("cannot open tuning spec"), qPrintable(missing.err));
  }

  void schema_of_tuning_specs() {
    const auto r = run_smc_sim({"schema", "--tune"});
    QCOMPARE(r.code, 0);
    QJsonParseError e;
    const auto doc = QJsonDocument::fromJson(r.out.toUtf8(), &e).object();
    QCOMPARE(e.error, QJsonParseError::NoError);
    QVERIFY(doc["title"].toString().contains("tuning spec"));
    QVERIFY(doc["properties"].toObject().contains("optimizer"));
    // Without --tune: the scenario schema, as before.
    const auto s = run_smc_sim({"schema"});
    QVERIFY(QJsonDocument::fromJson(s.out.toUtf8()).object()["title"].toString().contains("scenario"));
  }
};

QTEST_GUILESS_MAIN(TestSmcSimTune)
#include "test_smc_sim_tune.moc"
