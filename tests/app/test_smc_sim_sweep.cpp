// smc-sim sweep / merge / robust as a user runs them: the same bytes in results.csv whatever --jobs,
// --shard + merge or an interruption and --resume; merge refuses shards of another spec; --point K agrees
// with its row and with its printed smc-sim run command (also for points spread over the benchmark's gain
// grid, run after one another in one thread, as a sweep runs them); a diverging point is a row; the
// robust report.
#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>
#include <csignal>

#include "run_smc_sim.h"

namespace {

// hosm and sgn x rho {0.2, 0.5} x 3 draws of J (relative normal): 12 short points.
const char* kSmallSpec = R"({"format": "smc-workbench-sweep", "version": 1, "name": "small",
  "base": {"sim": {"duration_s": 0.3}},
  "controllers": ["hosm", "sgn"],
  "axes": [{"key": "gains.hosm_rho", "kind": "values", "values": [0.2, 0.5]},
           {"key": "plant.J_kg_m2", "kind": "normal", "mean": 1, "sd": 0.2, "relative": true}],
  "points": 3, "seed": %1})";

QByteArray read_all(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

void write(const QString& path, const QByteArray& text) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
  f.write(text);
}

QJsonObject read_json(const QString& path) {
  return QJsonDocument::fromJson(read_all(path)).object();
}

QList<QByteArray> lines(const QByteArray& text) {
  auto l = text.split('\n');
  if (!l.isEmpty() && l.back().isEmpty()) l.pop_back();
  return l;
}

bool close_rel(double a, double b, double rel) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);  // a metric that does not apply
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)) || a == b;
}

}  // namespace

class TestSmcSimSweep : public QObject {
  Q_OBJECT

  QTemporaryDir tmp_;
  QString spec_, reference_;  // the small spec and its --jobs 1 results.csv

  QString path(const QString& name) const { return tmp_.filePath(name); }

  QString write_spec(const QString& name, const QByteArray& text) {
    write(path(name), text);
    return path(name);
  }

 private slots:
  void initTestCase() {
    QVERIFY(tmp_.isValid());
    spec_ = write_spec("small.json", QString(kSmallSpec).arg(7).toUtf8());
    const auto r = run_smc_sim({"sweep", spec_, "--out", path("jobs1"), "--jobs", "1"});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    reference_ = path("jobs1/results.csv");
    const auto rows = lines(read_all(reference_));
    QCOMPARE(rows.size(), 13);  // header + 12 points
    QVERIFY(rows[0].startsWith(
        "index,controller,gains.hosm_rho,plant.J_kg_m2,status,t_end_s,samples,theta_err_max_rad"));
    QVERIFY(rows[0].endsWith(",cause"));
    QVERIFY(rows[1].startsWith("0,hosm,0.2,"));
    QVERIFY(rows[2].startsWith("1,sgn,0.2,"));  // the controller varies fastest
    const auto info = read_json(path("jobs1/sweep.json"));
    QCOMPARE(info["status"].toString(), QString("complete"));
    QCOMPARE(info["points"].toObject()["done"].toInt(), 12);
    QVERIFY(info["wall_time_s"].toDouble() > 0);
    QVERIFY(QFile::exists(path("jobs1/base.json")));
  }

  void jobsGiveTheSameBytes() {
    const auto r = run_smc_sim({"sweep", spec_, "--out", path("jobs2"), "--jobs", "2"});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QCOMPARE(read_all(path("jobs2/results.csv")), read_all(reference_));
  }

  void shardsMergeIntoTheSingleRun() {
    for (const char* shard : {"0/3", "1/3", "2/3"}) {
      const auto r =
          run_smc_sim({"sweep", spec_, "--out", path(QString("shard%1").arg(shard[0])), "--shard", shard});
      QVERIFY2(r.code == 0, qPrintable(r.err));
    }
    QCOMPARE(lines(read_all(path("shard1/results.csv"))).size(), 5);  // header + points 1, 4, 7, 10
    const auto m =
        run_smc_sim({"merge", path("shard2"), path("shard0"), path("shard1"), "--out", path("merged")});
    QVERIFY2(m.code == 0, qPrintable(m.err));
    QCOMPARE(read_all(path("merged/results.csv")), read_all(reference_));
    QCOMPARE(read_json(path("merged/sweep.json"))["spec_hash"],
             read_json(path("jobs1/sweep.json"))["spec_hash"]);
    // The merged folder is a sweep folder like any other: robust reads it.
    QCOMPARE(run_smc_sim({"robust", path("merged")}).code, 0);
  }

  void mergeRefusesOtherSpecsAndMissingShards() {
    const QString other = write_spec("other.json", QString(kSmallSpec).arg(8).toUtf8());  // another seed
    QCOMPARE(run_smc_sim({"sweep", other, "--out", path("other1"), "--shard", "1/3"}).code, 0);
    const auto r =
        run_smc_sim({"merge", path("shard0"), path("other1"), path("shard2"), "--out", path("bad")});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("is a sweep of another spec") && r.err.contains("cannot be merged"),
             qPrintable(r.err));
    QVERIFY(!QFile::exists(path("bad/results.csv")));
    const auto missing = run_smc_sim({"merge", path("shard0"), path("shard2"), "--out", path("bad")});
    QCOMPARE(missing.code, 2);
    QVERIFY2(missing.err.contains("shard 1/3 is missing"), qPrintable(missing.err));
  }

  void resumeAfterATornFile() {
    // A results.csv cut in the middle of a row (a killed machine): --resume keeps the complete rows,
    // drops the torn one and runs the rest; the result is the single run's, byte for byte.
    QVERIFY(QDir().mkpath(path("torn")));
    for (const char* f : {"results.csv", "sweep.json", "base.json"})
      QVERIFY(QFile::copy(path(QString("jobs1/") + f), path(QString("torn/") + f)));
    const QByteArray full = read_all(reference_);
    const auto cut = full.indexOf('\n', full.indexOf('\n') + 1) + 1 + 40;  // header, row 0, 40 bytes of row 1
    const auto later = full.left(full.indexOf('\n', cut) + 1 + 300);       // 40 bytes and one more torn row
    write(path("torn/results.csv"), full.left(cut));
    auto r = run_smc_sim({"sweep", spec_, "--out", path("torn"), "--resume", "--jobs", "2"});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QCOMPARE(read_all(path("torn/results.csv")), full);
    QCOMPARE(read_json(path("torn/sweep.json"))["resumed_rows"].toInt(), 1);
    // A damaged row (not the expected index) ends the kept rows too.
    QByteArray bad = later;
    bad.replace(bad.indexOf("\n2,") + 1, 1, "9");
    write(path("torn/results.csv"), bad);
    QCOMPARE(run_smc_sim({"sweep", spec_, "--out", path("torn"), "--resume"}).code, 0);
    QCOMPARE(read_all(path("torn/results.csv")), full);
    // --resume of a folder of another spec is refused.
    const auto other = run_smc_sim({"sweep", path("other.json"), "--out", path("torn"), "--resume"});
    QCOMPARE(other.code, 2);
    QVERIFY2(other.err.contains("another spec"), qPrintable(other.err));
  }

  void interruptThenResume() {
    // SIGINT stops the sweep cleanly (finished rows kept, sweep.json "interrupted", exit code 130);
    // without --resume the folder is not overwritten; --resume finishes it with the same bytes.
    const QString spec = write_spec("long.json", R"({"format": "smc-workbench-sweep", "version": 1,
        "base": {"sim": {"duration_s": 0.5}},
        "axes": [{"key": "gains.hosm_W", "kind": "linear", "from": 4, "to": 16, "count": 2000}]})");
    QProcess p;
    p.start(QStringLiteral(SMC_SIM_PATH), {"sweep", spec, "--out", path("long"), "--jobs", "2"});
    QVERIFY(p.waitForStarted());
    // sweep.json appears once the handlers are in place (a slow sanitizer start-up must not see the
    // signal before them); then let some points run.
    QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(path("long/sweep.json")), 60000);
    QTest::qWait(100);
    ::kill(static_cast<pid_t>(p.processId()), SIGINT);
    QVERIFY(p.waitForFinished(120000));
    const QString err = QString::fromUtf8(p.readAllStandardError());
    const auto info = read_json(path("long/sweep.json"));
    const int done = info["points"].toObject()["done"].toInt();
    if (p.exitCode() == 0) QSKIP("the sweep finished before the signal arrived");
    QCOMPARE(p.exitCode(), 130);
    QVERIFY2(err.contains("--resume"), qPrintable(err));
    QCOMPARE(info["status"].toString(), QString("interrupted"));
    QVERIFY(done > 0 && done < 2000);
    QCOMPARE(lines(read_all(path("long/results.csv"))).size(), done + 1);
    const auto again = run_smc_sim({"sweep", spec, "--out", path("long")});
    QCOMPARE(again.code, 2);
    QVERIFY2(again.err.contains("unfinished run of this sweep") && again.err.contains("--resume"),
             qPrintable(again.err));
    QCOMPARE(run_smc_sim({"sweep", spec, "--out", path("long"), "--resume"}).code, 0);
    QCOMPARE(read_json(path("long/sweep.json"))["status"].toString(), QString("complete"));
    QCOMPARE(run_smc_sim({"sweep", spec, "--out", path("long-ref")}).code, 0);
    QCOMPARE(read_all(path("long/results.csv")), read_all(path("long-ref/results.csv")));
  }

  void pointAgreesWithItsRowAndItsCommand() {
    const auto r = run_smc_sim({"sweep", spec_, "--out", path("point"), "--point", "5"});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    const auto out = lines(r.out.toUtf8());
    QCOMPARE(out.size(), 3);
    const auto ref = lines(read_all(reference_));
    QCOMPARE(out[0], ref[0]);
    QCOMPARE(out[1], ref[6]);  // point 5's row, the same bytes
    QVERIFY(!QFile::exists(path("point/results.csv")));
    // The printed command, run as printed: the same metrics to 1e-9 relative.
    QVERIFY2(out[2].startsWith("# smc-sim run "), out[2].constData());
    QStringList args = QString::fromUtf8(out[2].mid(14)).split(' ', Qt::SkipEmptyParts);
    QVERIFY(args.contains("--set") && args.contains("--controller"));
    const auto run = run_smc_sim(QStringList{"run"} + args);
    QVERIFY2(run.code == 0, qPrintable(run.err));
    const auto metrics = read_json(path("point/point-5/run.json"))["metrics"].toObject();
    const auto header = ref[0].split(','), row = ref[6].split(',');
    int checked = 0;
    for (qsizetype c = 0; c < header.size(); ++c) {
      if (!metrics.contains(QString(header[c]))) continue;
      // run.json writes a metric that does not apply (the step metrics of a cosine run) as null, the row as
      // nan.
      const auto json_value = metrics[QString(header[c])];
      const double a = json_value.isNull() ? std::nan("") : json_value.toDouble(), b = row[c].toDouble();
      QVERIFY2(close_rel(a, b, 1e-9), qPrintable(QString("%1: %2 vs %3").arg(header[c]).arg(a).arg(b)));
      ++checked;
    }
    QCOMPARE(checked, 15);  // every metric of run.json (11 + the 4 step-response metrics)
    QCOMPARE(run_smc_sim({"sweep", spec_, "--out", path("point"), "--point", "12"}).code, 2);
  }

  // Points of the benchmark preset spread over its W x lambda x rho grid, run in one shard (one thread:
  // the later runs reuse what the first left in the thread's caches, the reference samples and the
  // plant's tables): each row is the one --point K prints, and the printed smc-sim run command, a run
  // of its own in a new process, gives its metrics to 1e-9 relative (the worst difference is printed).
  void benchPointsAgreeWithTheirCommands() {
    // 5/2347: points 5, 2352, 4699, 7046, 9393 - every W, lambda and rho index differs.
    const auto shard = run_smc_sim(
        {"sweep", "bench-gain-grid", "--out", path("bench"), "--shard", "5/2347", "--jobs", "1", "--quiet"});
    QVERIFY2(shard.code == 0, qPrintable(shard.err));
    const auto rows = lines(read_all(path("bench/results.csv")));
    QCOMPARE(rows.size(), 6);
    const auto header = rows[0].split(',');
    double worst = 0.0;
    int checked = 0;
    for (qsizetype i = 1; i < rows.size(); ++i) {
      const QString k = QString::fromUtf8(rows[i].left(rows[i].indexOf(',')));
      const auto point =
          run_smc_sim({"sweep", "bench-gain-grid", "--out", path("bench-point"), "--point", k});
      QVERIFY2(point.code == 0, qPrintable(point.err));
      const auto out = lines(point.out.toUtf8());
      QCOMPARE(out.size(), 3);
      QCOMPARE(out[1], rows[i]);  // the same bytes alone as in the shard
      QVERIFY2(out[2].startsWith("# smc-sim run "), out[2].constData());
      const auto run =
          run_smc_sim(QStringList{"run"} + QString::fromUtf8(out[2].mid(14)).split(' ', Qt::SkipEmptyParts));
      const auto row = rows[i].split(',');
      // An untracked point's run ends with exit code 4 (tracking lost), as its row says.
      QVERIFY2(run.code == (row[5] == "untracked" ? 4 : 0), qPrintable(run.err));
      const auto metrics = read_json(path("bench-point/point-" + k + "/run.json"))["metrics"].toObject();
      for (qsizetype c = 0; c < header.size(); ++c) {
        if (!metrics.contains(QString(header[c]))) continue;
        const auto json_value = metrics[QString(header[c])];
        const double a = json_value.isNull() ? std::nan("") : json_value.toDouble(), b = row[c].toDouble();
        QVERIFY2(close_rel(a, b, 1e-9),
                 qPrintable(QString("point %1 %2: %3 vs %4").arg(k, header[c]).arg(a).arg(b)));
        if (a != b && !std::isnan(a))
          worst = std::max(worst, std::abs(a - b) / std::max(std::abs(a), std::abs(b)));
        ++checked;
      }
    }
    QCOMPARE(checked, 5 * 15);
    qInfo(
        "bench-gain-grid points 5, 2352, 4699, 7046, 9393: worst relative difference of a metric from its "
        "smc-sim run command: %g",
        worst);
  }

  void divergingPointIsARow() {
    // RK4 at 20 us is stable for Rc = 320 Ohm and not for 640 (the core-loss mode doubles): the sweep
    // goes on and the diverging point is a row with its time and cause.
    const QString spec = write_spec("diverge.json", R"({"format": "smc-workbench-sweep", "version": 1,
        "base": {"sim": {"duration_s": 0.2, "integration": "rk4", "rk4_step_s": 2e-5}},
        "axes": [{"key": "plant.R_c_Ohm", "kind": "values", "values": [640, 320]}]})");
    const auto r = run_smc_sim({"sweep", spec, "--out", path("diverge")});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    const auto rows = lines(read_all(path("diverge/results.csv")));
    QCOMPARE(rows.size(), 3);
    QVERIFY2(rows[1].startsWith("0,hosm,640,diverged,") && rows[1].contains("simulation diverged at t = "),
             rows[1].constData());
    QVERIFY2(rows[2].startsWith("1,hosm,320,tracked,") && rows[2].endsWith(","), rows[2].constData());
    QVERIFY(r.out.contains("1 diverged"));
  }

  void robustReport() {
    const auto r = run_smc_sim({"robust", spec_, "--out", path("robust")});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    const QString md = QString::fromUtf8(read_all(path("robust/robust.md")));
    QVERIFY(r.out.endsWith(md));
    for (const char* s : {"# Robustness report: small", "| hosm | 6 |", "| sgn | 6 |", "## hosm", "## sgn",
                          "| max \\|theta_err\\| | rad |", "Worst point: #", "smc-sim run "})
      QVERIFY2(md.contains(s), s);
    // The worst hosm point is the hosm row with the largest max |theta_err| (all are tracked here).
    const auto ref = lines(read_all(path("robust/results.csv")));
    const auto header = ref[0].split(',');
    const auto col = header.indexOf("theta_err_max_rad");
    double worst = -1;
    QByteArray worst_index;
    for (qsizetype k = 1; k < ref.size(); ++k) {
      const auto f = ref[k].split(',');
      if (f[1] == "hosm" && f[col].toDouble() > worst) {
        worst = f[col].toDouble();
        worst_index = f[0];
      }
    }
    QVERIFY2(md.contains("Worst point: #" + QString(worst_index) + " (tracked"), qPrintable(md));
    const auto csv = lines(read_all(path("robust/robust.csv")));
    QCOMPARE(csv.size(), 3);
    QVERIFY(csv[0].startsWith(
        "controller,points,tracked,untracked,diverged,tripped,invalid,tracked_fraction,worst_index,"
        "theta_err_max_rad_median,theta_err_max_rad_p95,theta_err_max_rad_worst"));
    const auto hosm = csv[1].split(',');
    QCOMPARE(hosm[0], QByteArray("hosm"));
    QCOMPARE(hosm[8], worst_index);
    QCOMPARE(hosm[11].toDouble(), worst);
  }

  void badSpecsAreRefusedByName() {
    const QString spec = write_spec("bad.json", R"({"format": "smc-workbench-sweep", "version": 1,
        "axes": [{"key": "gains.hosm_Z", "kind": "values", "values": [1]}]})");
    const auto r = run_smc_sim({"sweep", spec, "--out", path("bad")});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("axes[0].key: unknown key gains.hosm_Z"), qPrintable(r.err));
    const auto shard = run_smc_sim({"sweep", spec_, "--out", path("bad"), "--shard", "3/2"});
    QVERIFY2(shard.code == 2 && shard.err.contains("--shard"), qPrintable(shard.err));
  }

  void presetByNameAndSchema() {
    const auto s = run_smc_sim({"schema", "--sweep"});
    QCOMPARE(s.code, 0);
    const auto doc = QJsonDocument::fromJson(s.out.toUtf8()).object();
    QVERIFY(doc["title"].toString().contains("sweep spec"));
    QVERIFY(doc["properties"].toObject().contains("axes"));
    const auto p = run_smc_sim({"sweep", "fig11-rho", "--out", path("fig11"), "--point", "0"});
    QVERIFY2(p.code == 0, qPrintable(p.err));
    QVERIFY(p.out.contains("\n0,hosm,0.1,tracked,"));
  }
};

QTEST_GUILESS_MAIN(TestSmcSimSweep)
#include "test_smc_sim_sweep.moc"
