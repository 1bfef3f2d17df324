// Host-side pieces without a real target: endpoint parsing, the byte inspector, the recorder and
// its reader, and the link state machine against a scripted fake target on TCP (read-back
// mismatch with rollback, silence, handshake timeout, reconnect, the execution-profile poll).
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <array>
#include <map>

#include "hardware/byte_inspector.h"
#include "hardware/protocol/schema.h"
#include "hardware/target_link.h"
#include "hardware/telemetry_recorder.h"
#include "tests/support/fake_target_server.h"

using namespace smc;
using namespace smc::hardware;
using namespace smc::protocol;

namespace {

// A target written in a few lines: answers HELLO, HEARTBEAT, PARAM_READ and PARAM_WRITE; the write of
// `skew_id` is "applied" as value + 1 (a target that rounds or clamps silently). GET_STATS: as
// `stats_mode` says (a profile, STATUS unknown_message like a target without one, or silence).
class FakeTarget : public test::FakeTargetServer {
 public:
  void on_frame(const Frame& f) override {
    ++frames;
    switch (static_cast<MsgType>(f.type)) {
      case MsgType::hello: {
        if (!answer_hello) return;
        Hello h;
        h.role = Role::target;
        h.schema_hash = schema_hash();
        h.tick_Hz = 5000;
        h.firmware_id.assign("fake");
        send(h);
        TelemetryHeader th;
        th.channel_count = 1;
        th.channels[0].name.assign("theta_err");
        th.channels[0].unit.assign("rad");
        send(th);
        send(AuthChallenge{});  // no key, not required: a v3 target on a local link
        return;
      }
      case MsgType::heartbeat: {
        Heartbeat hb;
        if (decode_message(f, hb) == DecodeStatus::ok) send(hb);
        return;
      }
      case MsgType::param_read: {
        ParamRead r;
        if (decode_message(f, r) != DecodeStatus::ok) return;
        send(ParamValue{r.id, ParamStatus::ok, values[key(r.id)]});
        return;
      }
      case MsgType::param_write: {
        ParamWrite w;
        if (decode_message(f, w) != DecodeStatus::ok) return;
        ++writes;
        values[key(w.id)] = w.id == skew_id ? w.value + 1.0 : w.value;
        send(ParamValue{w.id, ParamStatus::ok, values[key(w.id)]});
        return;
      }
      case MsgType::get_stats: {
        ++stats_requests;
        if (stats_mode == StatsMode::answer) {
          TargetStats st = stats;
          st.control_ticks = static_cast<std::uint64_t>(stats_requests) * 2500;  // 0.5 s at 5 kHz
          send(st);
        } else if (stats_mode == StatsMode::unknown) {
          Status status;
          status.answers = f.type;
          status.result = CommandResult::unknown_message;
          send(status);
        }
        return;
      }
      default:
        return;
    }
  }
  static int key(ParamId id) { return static_cast<int>(id.table) * 1000 + id.row; }

  std::map<int, double> values;
  ParamId skew_id{ParamTable::controller_gains, 0xFFFF};
  enum class StatsMode { answer, unknown, silent };
  StatsMode stats_mode = StatsMode::silent;
  TargetStats stats;
  int stats_requests = 0;
  bool answer_hello = true;
  int frames = 0;
  int writes = 0;
};

ParamId id_of(const char* key) {
  ParamId id;
  if (!find_param(key, id)) qFatal("no parameter %s", key);
  return id;
}

}  // namespace

class TestLinkUnits : public QObject {
  Q_OBJECT
 private slots:
  void endpoints_parse_and_print() {
    LinkEndpoint e;
    QString err;
    QVERIFY(parse_endpoint(QStringLiteral("/dev/ttyACM0"), e, err));
    QCOMPARE(e.kind, LinkEndpoint::Kind::serial);
    QCOMPARE(e.port_name, QStringLiteral("/dev/ttyACM0"));
    QCOMPARE(e.baud, 921600);
    QVERIFY(parse_endpoint(QStringLiteral("/dev/ttyUSB1@3000000+rtscts"), e, err));
    QCOMPARE(e.baud, 3000000);
    QCOMPARE(e.flow, FlowControl::hardware);
    QCOMPARE(e.to_string(), QStringLiteral("/dev/ttyUSB1@3000000+rtscts"));
    QVERIFY(parse_endpoint(QStringLiteral("tcp://192.168.1.20:5555"), e, err));
    QCOMPARE(e.kind, LinkEndpoint::Kind::tcp);
    QCOMPARE(e.host, QStringLiteral("192.168.1.20"));
    QCOMPARE(e.tcp_port, quint16{5555});
    QVERIFY(parse_endpoint(QStringLiteral("localhost:7"), e, err));
    QCOMPARE(e.to_string(), QStringLiteral("tcp://localhost:7"));
    QVERIFY(!parse_endpoint(QStringLiteral("localhost:70000"), e, err));
    QVERIFY2(err.contains(QStringLiteral("70000")), qPrintable(err));
    QVERIFY(!parse_endpoint(QStringLiteral("/dev/ttyS0@12"), e, err));
    QVERIFY2(err.contains(QStringLiteral("baud")), qPrintable(err));
    QVERIFY(!parse_endpoint(QStringLiteral("  "), e, err));
    QVERIFY(!parse_endpoint(QStringLiteral("tcp://nohost"), e, err));
  }

  void inspector_keeps_the_latest_bytes() {
    ByteInspector in(32);
    in.record(ByteInspector::Direction::tx, QByteArray("\xA5\x5A\x02", 3), 1000);
    in.record(ByteInspector::Direction::rx, QByteArray(40, 'x'), 1001);
    QCOMPARE(in.size_bytes(), qsizetype{32});
    const QString dump = in.hex_dump();
    QVERIFY2(!dump.contains(QStringLiteral("TX")), qPrintable(dump));  // the TX chunk was pushed out
    QVERIFY(dump.contains(QStringLiteral("RX 32 bytes")));
    QCOMPARE(hex_lines(QByteArray("\xA5Z", 2)).left(18), QStringLiteral("00000000  A5 5A   "));
    QVERIFY(hex_lines(QByteArray("\xA5Z", 2)).contains(QStringLiteral("|.Z|")));
  }

  void recorder_round_trip_and_damage() {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("r.csv"));
    TelemetryRecorder rec;
    QVERIFY(rec.open(
        path, {{QStringLiteral("a"), QStringLiteral("rad")}, {QStringLiteral("b"), QStringLiteral("A")}},
        5000, QStringLiteral("fw 1"), 100));
    const float values[] = {1.5f, -2.0f, 0.1f, 3.0f, 7.0f, 8.0f};
    const float scales[] = {1.0f, 0.5f};
    rec.append(100, 2, 2, 3, values, scales);
    rec.close();
    Recording r;
    QString err;
    QVERIFY2(read_recording(path, r, err), qPrintable(err));
    QCOMPARE(r.firmware_id, QStringLiteral("fw 1"));
    QCOMPARE(r.tick_Hz, 5000u);
    QCOMPARE(r.channels.size(), std::size_t{2});
    QCOMPARE(r.channels[1].unit, QStringLiteral("A"));
    QCOMPARE(r.ticks, (std::vector<std::uint64_t>{100, 102, 104}));
    QCOMPARE(r.t_s[2], 4.0 / 5000.0);
    QCOMPARE(static_cast<float>(r.columns[0][1]), 0.1f);  // float32 values round-trip
    QCOMPARE(r.columns[1][0], -1.0);                      // scaled
    QVERIFY(!r.truncated_last_line);

    // A crash mid-line: the partial row is skipped and reported.
    QFile f(path);
    QVERIFY(f.open(QIODevice::Append));
    f.write("106,0.0012,4");
    f.close();
    QVERIFY(read_recording(path, r, err));
    QCOMPARE(r.ticks.size(), std::size_t{3});
    QVERIFY(r.truncated_last_line);

    // A damaged row is an error naming the line.
    QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
    f.write(
        "# smc-workbench hardware recording, firmware \"x\", tick_Hz 10\ntick,t [s],a "
        "[rad]\n1,0.1,2\n2,zz,3\n");
    f.close();
    QVERIFY(!read_recording(path, r, err));
    QVERIFY2(err.contains(QStringLiteral(":4:")), qPrintable(err));
    QVERIFY(!read_recording(dir.filePath(QStringLiteral("missing.csv")), r, err));
    QVERIFY(err.contains(QStringLiteral("cannot read")));
  }

  void read_back_mismatch_rolls_back() {
    FakeTarget fake;
    const ParamId lambda = id_of("hosm_lambda");
    const ParamId W = id_of("hosm_W");
    const ParamId rho = id_of("hosm_rho");
    fake.values[FakeTarget::key(lambda)] = 0.1;
    fake.values[FakeTarget::key(W)] = 5.0;
    fake.values[FakeTarget::key(rho)] = 0.5;
    fake.skew_id = W;
    TargetLink link;
    link.connect_to(LinkEndpoint::tcp(QStringLiteral("127.0.0.1"), fake.server.serverPort()), LinkOptions{});
    QTRY_COMPARE_WITH_TIMEOUT(link.state(), LinkState::ready, 5000);
    QCOMPARE(link.target().firmware_id, QStringLiteral("fake"));
    QSignalSpy done(&link, &TargetLink::upload_finished);
    link.apply_params({{lambda, 0.2}, {W, 6.0}, {rho, 0.6}});
    QTRY_VERIFY_WITH_TIMEOUT(!done.isEmpty(), 5000);
    const auto r = done.takeFirst().at(0).value<UploadResult>();
    QVERIFY(!r.ok);
    QVERIFY2(r.message.contains(QStringLiteral("mismatch")) && r.message.contains(QStringLiteral("hosm_W")),
             qPrintable(r.message));
    // W's restore (5) is skewed to 6 by this target too: the rollback is reported as incomplete.
    QVERIFY(!r.rolled_back);
    QVERIFY2(r.message.contains(QStringLiteral("restoring failed: hosm_W holds 6")), qPrintable(r.message));
    QCOMPARE(fake.values[FakeTarget::key(lambda)], 0.1);  // restored
    QCOMPARE(fake.values[FakeTarget::key(W)], 6.0);
    QCOMPARE(fake.values[FakeTarget::key(rho)], 0.5);  // never written

    // A mismatch on the first value: nothing else is written, and it alone is restored.
    fake.skew_id = lambda;
    fake.values[FakeTarget::key(W)] = 5.0;
    const int writes_before = fake.writes;
    link.apply_params({{lambda, 0.2}, {W, 6.0}});
    QTRY_VERIFY_WITH_TIMEOUT(!done.isEmpty(), 5000);
    const auto r2 = done.takeFirst().at(0).value<UploadResult>();
    QVERIFY(!r2.ok);
    QCOMPARE(fake.writes - writes_before, 2);  // the write and its restore
    QCOMPARE(fake.values[FakeTarget::key(W)], 5.0);

    // A clean upload.
    fake.skew_id = ParamId{ParamTable::controller_gains, 0xFFFF};
    link.apply_params({{lambda, 0.2}, {W, 6.0}});
    QTRY_VERIFY_WITH_TIMEOUT(!done.isEmpty(), 5000);
    const auto ok = done.takeFirst().at(0).value<UploadResult>();
    QVERIFY2(ok.ok, qPrintable(ok.message));
    QCOMPARE(ok.written, 2);
    QCOMPARE(fake.values[FakeTarget::key(lambda)], 0.2);
  }

  void stats_are_polled_beside_the_requests() {
    FakeTarget fake;
    fake.stats_mode = FakeTarget::StatsMode::answer;
    fake.stats.clock_Hz = 168000000;
    fake.stats.control_Hz = 10000;
    fake.stats.cycles_mean = 5040;
    fake.stats.overruns = 2;
    const ParamId lambda = id_of("hosm_lambda");
    fake.values[FakeTarget::key(lambda)] = 0.1;
    TargetLink link;
    LinkOptions o;
    o.stats_period_ms = 50;
    QSignalSpy stats(&link, &TargetLink::stats_received);
    QSignalSpy unavailable(&link, &TargetLink::stats_unavailable);
    QSignalSpy done(&link, &TargetLink::upload_finished);
    link.connect_to(LinkEndpoint::tcp(QStringLiteral("127.0.0.1"), fake.server.serverPort()), o);
    QTRY_COMPARE_WITH_TIMEOUT(link.state(), LinkState::ready, 5000);
    // Uploads while the poll goes on: neither answer is taken for the other's.
    for (int k = 0; k < 5; ++k) {
      link.apply_params({{lambda, 0.2 + 0.01 * k}});
      QTRY_VERIFY_WITH_TIMEOUT(!done.isEmpty(), 5000);
      const auto r = done.takeFirst().at(0).value<UploadResult>();
      QVERIFY2(r.ok, qPrintable(r.message));
    }
    QTRY_VERIFY_WITH_TIMEOUT(stats.size() >= 4, 5000);
    const auto first = stats.first().at(0).value<TargetStats>();
    QCOMPARE(first.clock_Hz, 168000000u);
    QCOMPARE(first.control_Hz, 10000u);
    QCOMPARE(first.cycles_mean, 5040u);
    QCOMPARE(first.overruns, 2u);
    QVERIFY(stats.last().at(0).value<TargetStats>().control_ticks > first.control_ticks);
    QVERIFY(unavailable.isEmpty());
    QVERIFY(link.stats_supported());
    QCOMPARE(link.counters().undecodable, 0u);
    QCOMPARE(link.counters().retransmits, 0u);
    QCOMPARE(link.state(), LinkState::ready);
  }

  void an_old_target_is_asked_once_and_the_link_stays_up() {
    FakeTarget fake;
    fake.stats_mode = FakeTarget::StatsMode::unknown;
    const ParamId W = id_of("hosm_W");
    fake.values[FakeTarget::key(W)] = 5.0;
    TargetLink link;
    LinkOptions o;
    o.stats_period_ms = 50;
    QSignalSpy stats(&link, &TargetLink::stats_received);
    QSignalSpy unavailable(&link, &TargetLink::stats_unavailable);
    link.connect_to(LinkEndpoint::tcp(QStringLiteral("127.0.0.1"), fake.server.serverPort()), o);
    QTRY_COMPARE_WITH_TIMEOUT(link.state(), LinkState::ready, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(!unavailable.isEmpty(), 5000);
    QVERIFY2(unavailable.first().at(0).toString().contains(QStringLiteral("unknown")),
             qPrintable(unavailable.first().at(0).toString()));
    QVERIFY(!link.stats_supported());
    // A poll may have left before the first answer came; let it arrive, then count.
    QTest::qWait(100);
    const int asked = fake.stats_requests;
    QCOMPARE(link.stats_requests_sent(), asked);
    QVERIFY(asked >= 1 && asked <= 3);
    QTest::qWait(300);
    QCOMPARE(fake.stats_requests, asked);  // no more requests
    QCOMPARE(unavailable.size(), 1);
    QVERIFY(stats.isEmpty());
    QCOMPARE(link.state(), LinkState::ready);
    // The parameter requests are unaffected.
    QSignalSpy reads(&link, &TargetLink::params_read);
    link.read_params({W});
    QTRY_VERIFY_WITH_TIMEOUT(!reads.isEmpty(), 5000);
    QVERIFY2(reads.first().at(1).toString().isEmpty(), qPrintable(reads.first().at(1).toString()));
    QCOMPARE(reads.first().at(0).value<QVector<ParamAssignment>>().front().value, 5.0);

    // A new connection asks again (it may be another target).
    link.disconnect_from();
    fake.stats_mode = FakeTarget::StatsMode::answer;
    fake.stats.clock_Hz = 1000000000;
    link.connect_to(LinkEndpoint::tcp(QStringLiteral("127.0.0.1"), fake.server.serverPort()), o);
    QTRY_VERIFY_WITH_TIMEOUT(!stats.isEmpty(), 5000);
    QVERIFY(link.stats_supported());
  }

  void a_silent_target_is_reported_and_polling_can_be_off() {
    FakeTarget fake;  // ignores GET_STATS, like a target that drops unknown frames
    TargetLink link;
    LinkOptions o;
    o.stats_period_ms = 20;
    QSignalSpy unavailable(&link, &TargetLink::stats_unavailable);
    link.connect_to(LinkEndpoint::tcp(QStringLiteral("127.0.0.1"), fake.server.serverPort()), o);
    QTRY_COMPARE_WITH_TIMEOUT(link.state(), LinkState::ready, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(!unavailable.isEmpty(), 5000);
    QVERIFY2(unavailable.first().at(0).toString().contains(QStringLiteral("no answer")),
             qPrintable(unavailable.first().at(0).toString()));
    QTest::qWait(200);
    QCOMPARE(unavailable.size(), 1);  // said once
    QCOMPARE(link.state(), LinkState::ready);
    link.disconnect_from();

    o.stats_period_ms = 0;
    link.connect_to(LinkEndpoint::tcp(QStringLiteral("127.0.0.1"), fake.server.serverPort()), o);
    QTRY_COMPARE_WITH_TIMEOUT(link.state(), LinkState::ready, 5000);
    const int before = fake.stats_requests;
    QTest::qWait(200);
    QCOMPARE(fake.stats_requests, before);
    QCOMPARE(link.stats_requests_sent(), 0);
  }

  void silence_means_disconnected_and_reconnect_backs_off() {
    FakeTarget fake;
    TargetLink link;
    LinkOptions o;
    o.auto_reconnect = true;
    QSignalSpy states(&link, &TargetLink::state_changed);
    link.connect_to(LinkEndpoint::tcp(QStringLiteral("127.0.0.1"), fake.server.serverPort()), o);
    QTRY_COMPARE_WITH_TIMEOUT(link.state(), LinkState::ready, 5000);
    QTest::qWait(200);
    QCOMPARE(link.state(), LinkState::ready);  // heartbeats keep it alive
    QVERIFY(link.counters().rtt_ms >= 0.0);
    fake.quiet = true;
    QElapsedTimer t;
    t.start();
    QTRY_COMPARE_WITH_TIMEOUT(link.state(), LinkState::disconnected, 3000);
    // Not before the silence timeout (500 ms by default), and within the 1 s a run may take to end.
    QVERIFY2(t.elapsed() >= o.silence_timeout_ms - 20 && t.elapsed() <= 1000,
             qPrintable(QString::number(t.elapsed())));
    QVERIFY(states.last().at(1).toString().contains(QStringLiteral("no data")));
    fake.quiet = false;
    QTRY_COMPARE_WITH_TIMEOUT(link.state(), LinkState::ready, 5000);  // reconnected
  }

  void handshake_timeout_names_the_endpoint() {
    FakeTarget fake;
    fake.answer_hello = false;
    TargetLink link;
    LinkOptions o;
    o.handshake_timeout_ms = 300;
    QSignalSpy states(&link, &TargetLink::state_changed);
    link.connect_to(LinkEndpoint::tcp(QStringLiteral("127.0.0.1"), fake.server.serverPort()), o);
    QTRY_COMPARE_WITH_TIMEOUT(link.state(), LinkState::disconnected, 3000);
    const QString why = states.last().at(1).toString();
    QVERIFY2(why.contains(QStringLiteral("HELLO")) && why.contains(QString::number(fake.server.serverPort())),
             qPrintable(why));
    QVERIFY(fake.frames >= 2);  // HELLO was repeated
    QVERIFY(!link.inspector_dump().isEmpty());
  }

  void connection_refused_is_reported() {
    QTcpServer s;
    s.listen(QHostAddress::LocalHost, 0);
    const quint16 port = s.serverPort();
    s.close();
    TargetLink link;
    QSignalSpy states(&link, &TargetLink::state_changed);
    link.connect_to(LinkEndpoint::tcp(QStringLiteral("127.0.0.1"), port), LinkOptions{});
    QTRY_COMPARE_WITH_TIMEOUT(link.state(), LinkState::disconnected, 3000);
    QVERIFY(!states.last().at(1).toString().isEmpty());
    link.connect_to(LinkEndpoint::serial(QStringLiteral("/nonexistent/tty")), LinkOptions{});
    QTRY_COMPARE_WITH_TIMEOUT(link.state(), LinkState::disconnected, 3000);
    QVERIFY2(states.last().at(1).toString().contains(QStringLiteral("/nonexistent/tty")),
             qPrintable(states.last().at(1).toString()));
  }
};

QTEST_GUILESS_MAIN(TestLinkUnits)
#include "test_link_units.moc"
