// Session files, version 2 (issue 14): run data as CBOR byte strings of little-endian doubles. Two paper
// runs take 8 bytes a value (version 1's JSON arrays took about 2.1 times that: 9.2 MB), read back bit
// for bit; a version-1 file written by the old writer still opens; corrupt or truncated binary files
// are refused with a message.
#include <QElapsedTimer>
#include <QFile>
#include <QTest>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "model/runner.h"
#include "model/sinks.h"
#include "ui/session_io.h"

using namespace smc;
using namespace smc::ui;
using nlohmann::json;

namespace {

QString refusal(const QByteArray& bytes) {
  const auto r = session_from_bytes(bytes);
  const auto* e = std::get_if<QString>(&r);
  return e ? *e : QString();
}

template <typename T>
QString error_of(const std::variant<T, QString>& r) {
  const auto* e = std::get_if<QString>(&r);
  return e ? *e : QString();
}

bool same_bits(const model::Sample& a, const model::Sample& b) {
  for (const auto& c : model::kSampleColumns)
    if (std::memcmp(&(a.*(c.field)), &(b.*(c.field)), sizeof(double)) != 0) return false;
  return a.flags == b.flags;
}

// A version-2 binary file of a document built here (the writer never writes these).
QByteArray cbor_file(const json& doc) {
  const auto bytes = json::to_cbor(doc);
  return QByteArray("\xd9\xd9\xf7", 3) +
         QByteArray(reinterpret_cast<const char*>(bytes.data()), static_cast<qsizetype>(bytes.size()));
}

json minimal_doc() {
  return {{"format", "smc-workbench-session"},
          {"version", 2},
          {"scenario", {{"format", "smc-workbench-scenario"}, {"version", 2}}}};
}

// A run whose every column holds `n` doubles (`short_column` one fewer).
json run_with_data(std::size_t n, const char* short_column = nullptr) {
  json data = json::object();
  for (const auto& c : model::kSampleColumns)
    data[c.name] = json::binary(std::vector<std::uint8_t>(
        8 * (n - (short_column && std::string_view(short_column) == c.name ? 1 : 0)), 0));
  data["flags"] = json::binary(std::vector<std::uint8_t>(4 * n, 0));
  return {
      {"name", "a"}, {"scenario", {{"format", "smc-workbench-scenario"}, {"version", 2}}}, {"data", data}};
}

}  // namespace

class TestSessionCompact : public QObject {
  Q_OBJECT
 private slots:
  void twoPaperRunsTakeEightBytesAValue() {
    Session s;
    s.scenario = model::paper_scenario();
    for (const auto c : {control::ControllerKind::hosm, control::ControllerKind::sgn}) {
      SessionRun r;
      r.name = QStringLiteral("run");
      r.colour = QColor(Qt::red);
      r.scenario = model::paper_scenario(c);
      model::RecorderSink rec;
      model::run_scenario(r.scenario, &rec);
      r.samples = std::move(rec.samples);
      r.has_data = true;
      s.runs.push_back(std::move(r));
    }
    QElapsedTimer timer;
    timer.start();
    const QByteArray bytes = session_to_bytes(s, true);
    const double save_ms = static_cast<double>(timer.nsecsElapsed()) / 1e6;
    timer.restart();
    const auto back = session_from_bytes(bytes);
    const double open_ms = static_cast<double>(timer.nsecsElapsed()) / 1e6;
    const auto* b = std::get_if<Session>(&back);
    QVERIFY2(b, qPrintable(error_of(back)));
    std::size_t values = 0;
    for (const auto& r : s.runs) values += r.samples.size() * (std::size(model::kSampleColumns) + 1);
    qInfo("two paper runs: %zu samples, %lld bytes (%.2f bytes a value), encode %.1f ms, decode %.1f ms",
          s.runs[0].samples.size() + s.runs[1].samples.size(), static_cast<long long>(bytes.size()),
          static_cast<double>(bytes.size()) / static_cast<double>(values), save_ms, open_ms);
    // The requirement: binary, 8 bytes a double (4 a flags word) plus the scenarios (a few kB).
    std::size_t payload = 0;
    for (const auto& r : s.runs) payload += r.samples.size() * (8 * std::size(model::kSampleColumns) + 4);
    QVERIFY2(static_cast<std::size_t>(bytes.size()) <= payload + 64 * 1024,
             qPrintable(QStringLiteral("%1 bytes for a payload of %2").arg(bytes.size()).arg(payload)));
    QVERIFY(bytes.startsWith(QByteArray("\xd9\xd9\xf7", 3)));
    QCOMPARE(b->runs.size(), s.runs.size());
    for (std::size_t r = 0; r < s.runs.size(); ++r) {
      QCOMPARE(b->runs[r].samples.size(), s.runs[r].samples.size());
      for (std::size_t i = 0; i < s.runs[r].samples.size(); ++i)
        QVERIFY2(same_bits(b->runs[r].samples[i], s.runs[r].samples[i]), qPrintable(QString::number(i)));
      QCOMPARE(b->runs[r].scenario.controller, s.runs[r].scenario.controller);
    }
  }

  void aRecipeOnlySessionIsText() {
    Session s;
    SessionRun r;
    r.name = QStringLiteral("#1");
    r.scenario = model::paper_scenario();
    r.has_data = true;
    r.samples.resize(3);
    s.runs.push_back(r);
    const QByteArray bytes = session_to_bytes(s, false);
    QVERIFY2(bytes.startsWith('{') && bytes.contains("\"version\": 2"), bytes.left(200).constData());
    const auto back = session_from_bytes(bytes);
    QVERIFY(std::holds_alternative<Session>(back));
    QVERIFY(!std::get<Session>(back).runs[0].has_data);
  }

  // Written by the version-1 writer (commit 068c54d, QJsonDocument): it opens with its data.
  void aVersionOneFileOpens() {
    const auto r = load_session_file(QStringLiteral(SMC_SESSION_V1_FILE));
    const auto* s = std::get_if<Session>(&r);
    QVERIFY2(s, qPrintable(error_of(r)));
    QCOMPARE(s->runs.size(), std::size_t{2});
    QCOMPARE(s->runs[1].name, QStringLiteral("HW sgn"));
    QVERIFY(s->runs[1].hardware && s->runs[0].baseline);
    QCOMPARE(s->runs[1].end_reason, QStringLiteral("link lost"));
    QCOMPARE(s->runs[1].scenario.controller, control::ControllerKind::sgn);
    QCOMPARE(s->view.tab, 2);
    QCOMPARE(s->view.t_hi_s, 1.5);
    // The generator's values: column c of sample i in run k is 0.1 (i + 1) + c 1e-3 + k (t: 2e-4 i).
    const auto& smp = s->runs[1].samples;
    QCOMPARE(smp.size(), std::size_t{5});
    QCOMPARE(smp[4].flags, 13u);
    int c = 0;
    for (const auto& col : model::kSampleColumns) {
      const double expected = 0.1 * 5 + c++ * 1e-3 + 1;
      QCOMPARE(smp[4].*(col.field), expected);
    }
  }

  void truncatedOrCorruptBinaryFilesAreRefused() {
    Session s;
    SessionRun r;
    r.name = QStringLiteral("a");
    r.scenario = model::paper_scenario();
    r.has_data = true;
    r.samples.resize(50);
    s.runs.push_back(r);
    const QByteArray good = session_to_bytes(s, true);
    QCOMPARE(refusal(good), QString());
    for (int k = 1; k <= 16; ++k) {
      const QByteArray cut = good.left(good.size() * k / 17);
      const QString e = refusal(cut);
      QVERIFY2(e.contains("truncated or corrupt") || e.contains("not a session"),
               qPrintable(QString::number(cut.size()) + ": " + e));
    }
    QVERIFY(refusal(good.left(good.size() - 1)).contains("truncated or corrupt"));

    QCOMPARE(refusal(cbor_file(minimal_doc())), QString());
    json doc = minimal_doc();
    doc["runs"] = json::array({run_with_data(4, "theta")});
    const QString len = refusal(cbor_file(doc));
    QVERIFY2(len.contains("runs[0]: data column 'theta' is missing or has the wrong length"),
             qPrintable(len));
    doc["runs"] = json::array({run_with_data(4)});
    doc["runs"][0]["data"]["t"] = json::binary(std::vector<std::uint8_t>(31, 0));  // not whole doubles
    QVERIFY(refusal(cbor_file(doc)).contains("data column"));
    doc["runs"] = json::array({run_with_data(2)});
    std::vector<std::uint8_t> nan_bytes(16, 0);
    nan_bytes[14] = 0xf8;  // bytes 8..15: a quiet NaN, little-endian
    nan_bytes[15] = 0x7f;
    doc["runs"][0]["data"]["theta"] = json::binary(nan_bytes);
    const QString nan = refusal(cbor_file(doc));
    QVERIFY2(nan.contains("'theta' holds a value that is not finite (sample 1)"), qPrintable(nan));
    // CBOR can hold a NaN where JSON text cannot (the view's members are only type-checked): refused
    // by name before the document is built.
    doc = minimal_doc();
    doc["view"] = {{"t_lo_s", std::numeric_limits<double>::quiet_NaN()}};
    const QString view = refusal(cbor_file(doc));
    QVERIFY2(view.contains("view.t_lo_s: a number that is not finite"), qPrintable(view));
    doc = minimal_doc();
    doc["version"] = 3;
    QVERIFY(refusal(cbor_file(doc)).contains("newer version"));
    // A key twice: CBOR can say it; the check refuses it as in JSON text.
    QByteArray dup = cbor_file(json{{"format", "smc-workbench-session"}, {"version", 2}});
    dup[3] = static_cast<char>(0xa3);  // map of 3 pairs: the last pair read twice...
    dup.append(dup.mid(dup.indexOf("version") - 1));
    const QString d = refusal(dup);
    QVERIFY2(d.contains("duplicate key version"), qPrintable(d));
  }
};

QTEST_GUILESS_MAIN(TestSessionCompact)
#include "test_session_compact.moc"
