// The host driver (hardware/target_link.h) against the real virtual target smc-target, over a socat
// pty pair (test_link_pty) or TCP (test_link_tcp, the same source built with SMC_LINK_TCP).
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QTest>
#include <cmath>

#include "hardware/protocol/params.h"
#include "hardware/protocol/schema.h"
#include "hardware/target_link.h"
#include "link_fixture.h"
#include "model/closed_loop.h"
#include "model/scenario_io.h"
#include "model/sinks.h"

using namespace smc;
using namespace smc::hardware;

#ifdef SMC_LINK_TCP
constexpr bool kTcp = true;
#else
constexpr bool kTcp = false;
#endif

namespace {

model::Scenario paper() {
  auto r = model::load_scenario_file(SMC_PAPER_SCENARIO);
  if (auto* s = std::get_if<model::Scenario>(&r)) return *s;
  qFatal("cannot load %s: %s", SMC_PAPER_SCENARIO, std::get<std::string>(r).c_str());
}

protocol::ParamId id_of(const char* key) {
  protocol::ParamId id;
  if (!protocol::find_param(key, id)) qFatal("no parameter %s", key);
  return id;
}

struct Received {
  QVector<TelemetryBlock> blocks;
  QVector<qint64> arrival_ms;
  std::uint64_t samples() const {
    std::uint64_t n = 0;
    for (const auto& b : blocks) n += static_cast<std::uint64_t>(b.sample_count);
    return n;
  }
};

int channel(const TargetLink& link, const char* name) {
  for (int c = 0; c < link.channels().size(); ++c)
    if (link.channels()[c].name == QLatin1String(name)) return c;
  return -1;
}

double sample_field(const model::Sample& s, const QString& name) {
  for (const auto& col : model::kSampleColumns)
    if (name == QLatin1String(col.name)) return s.*col.field;
  return std::nan("");
}

}  // namespace

class TestLink : public QObject {
  Q_OBJECT

  std::unique_ptr<test::LinkFixture> fx;
  std::unique_ptr<TargetLink> link;
  Received rx;
  LinkOptions options;

  /// A new link whose telemetry blocks are collected in rx with their arrival times.
  void make_link() {
    link = std::make_unique<TargetLink>();
    connect(link.get(), &TargetLink::telemetry_received, this, [this](const TelemetryBlock& b) {
      rx.blocks.push_back(b);
      rx.arrival_ms.push_back(link->now_ms());
    });
  }

  bool connect_link(const LinkOptions& o = LinkOptions{}) {
    options = o;
    link->connect_to(fx->endpoint(), options);
    // A refusal or a handshake timeout ends in disconnected; wait for either outcome.
    (void)QTest::qWaitFor(
        [this] { return link->state() == LinkState::ready || link->state() == LinkState::disconnected; },
        40000);
    return link->state() == LinkState::ready;
  }

  UploadResult upload(const QVector<ParamAssignment>& values, bool local = true) {
    QSignalSpy spy(link.get(), &TargetLink::upload_finished);
    link->apply_params(values, local);
    if (spy.isEmpty() && !spy.wait(10000)) {
      UploadResult none;
      none.message = QStringLiteral("no upload result");
      return none;
    }
    return spy.takeFirst().at(0).value<UploadResult>();
  }

  RunRequest run_request(const model::Scenario& s) {
    RunRequest r;
    r.controller = s.controller;
    r.reference = s.reference;
    return r;
  }

  /// Simulates the scenario in-process: one Sample per position tick.
  std::vector<model::Sample> simulate(const model::Scenario& s) {
    model::ClosedLoop loop(s);
    model::RecorderSink rec;
    loop.run(rec);
    return rec.samples;
  }

  /// Every received sample equals the simulation at its tick (float tolerance). Returns the count.
  std::uint64_t compare_with(const std::vector<model::Sample>& sim, std::uint64_t run_tick0) {
    std::uint64_t checked = 0;
    double worst = 0.0;
    QString worst_what;
    for (const auto& b : rx.blocks) {
      for (int i = 0; i < b.sample_count; ++i) {
        const std::uint64_t k = b.first_tick + static_cast<std::uint64_t>(i) * b.decimation - run_tick0;
        if (k >= sim.size()) {
          qWarning("sample at run tick %llu beyond the simulation", static_cast<unsigned long long>(k));
          return 0;
        }
        for (int c = 0; c < b.channel_count; ++c) {
          const double want =
              static_cast<double>(static_cast<float>(sample_field(sim[k], link->channels()[c].name)));
          const double got = b.value(i, c);
          const double err = std::abs(got - want) / (1e-6 + 1e-5 * std::abs(want));
          if (!(err <= worst)) {
            worst = err;
            worst_what = QStringLiteral("%1 at tick %2: %3 vs %4")
                             .arg(link->channels()[c].name)
                             .arg(k)
                             .arg(got)
                             .arg(want);
          }
        }
        ++checked;
      }
    }
    if (worst > 1.0) {
      qWarning("worst mismatch %s", qPrintable(worst_what));
      return 0;
    }
    return checked;
  }

 private slots:
  void init() {
    if (!kTcp && !test::LinkFixture::have_socat())
      QSKIP("socat is not installed (scripts/deps.sh installs it)");
    fx = std::make_unique<test::LinkFixture>(kTcp);
    rx = Received{};
  }
  void cleanup() {
    link.reset();
    fx.reset();
  }

  void paper_run_matches_in_process_simulation() {
    QCOMPARE(fx->start({QStringLiteral("--speed"), QStringLiteral("4")}), QString());
    make_link();
    // The execution profile, with the link state at each arrival.
    QVector<QPair<protocol::TargetStats, LinkState>> stats;
    connect(link.get(), &TargetLink::stats_received, this, [this, &stats](const protocol::TargetStats& st) {
      stats.push_back({st, link->state()});
    });
    QSignalSpy stats_unavailable(link.get(), &TargetLink::stats_unavailable);
    LinkOptions o;
    o.stats_period_ms = 100;  // several during the 0.5 s run
    QVERIFY(connect_link(o));
    QCOMPARE(link->target().schema_hash, protocol::schema_hash());
    QCOMPARE(link->channels().size(), 12);

    // Tuned gains written with read-back; the simulation uses the same.
    model::Scenario s = paper();
    s.gains.hosm_W = static_cast<control::real_t>(6.5);
    s.gains.hosm_lambda = static_cast<control::real_t>(0.2);
    protocol::ParamSet set;
    set.gains = s.gains;
    const UploadResult up = upload(param_assignments(set, true, false, false));
    QVERIFY2(up.ok, qPrintable(up.message));
    QCOMPARE(up.written,
             static_cast<int>(protocol::param_table_size(protocol::ParamTable::controller_gains)));

    QSignalSpy started(link.get(), &TargetLink::run_started);
    QSignalSpy finished(link.get(), &TargetLink::run_finished);
    link->start_run(run_request(s));
    QTRY_VERIFY_WITH_TIMEOUT(!finished.isEmpty(), 20000);
    QCOMPARE(started.size(), 1);
    const auto summary = finished.takeFirst().at(0).value<RunSummary>();
    QCOMPARE(summary.end, QStringLiteral("completed"));
    QCOMPARE(link->state(), LinkState::ready);
    QCOMPARE(link->counters().lost_frames, 0u);
    QCOMPARE(link->counters().sequence_gaps, 0u);
    QCOMPARE(link->counters().crc_errors, 0u);
    // STATS came periodically, from smc-target's wall clock, with a cost per tick once it ran (checked
    // now: the simulation below stalls the event loop for longer than the link timeout).
    const qsizetype at_end = stats.size();
    QTRY_VERIFY_WITH_TIMEOUT(stats.size() > at_end && stats.size() >= 4, 5000);  // one after the run
    QVERIFY(stats_unavailable.isEmpty());
    QVERIFY(link->stats_supported());
    int during_run = 0;
    for (qsizetype k = 0; k < stats.size(); ++k) {
      const auto& st = stats[k].first;
      QCOMPARE(st.clock_Hz, 1000000000u);
      QCOMPARE(st.control_Hz, 5000u);
      QCOMPARE(st.stack_size_bytes, 0u);  // smc-target has no stack figure
      QCOMPARE(st.telemetry_dropped, 0u);
      if (k > 0) QVERIFY(st.control_ticks >= stats[k - 1].first.control_ticks);
      if (stats[k].second == LinkState::running && st.control_ticks > 0) {
        ++during_run;
        QVERIFY(st.cycles_mean > 0 && st.cycles_last > 0);
        QVERIFY(st.cycles_max >= st.cycles_mean);
        QVERIFY2(st.cycles_mean < 200000, qPrintable(QString::number(st.cycles_mean)));  // < a 200 us tick
      }
    }
    QVERIFY2(during_run >= 1, qPrintable(QString::number(stats.size())));
    QCOMPARE(stats.last().first.control_ticks, std::uint64_t{10000});  // one per position tick
    QCOMPARE(link->counters().undecodable, 0u);
    const auto sim = simulate(s);
    QCOMPARE(rx.samples(), static_cast<std::uint64_t>(sim.size()));
    QCOMPARE(compare_with(sim, rx.blocks.front().first_tick), static_cast<std::uint64_t>(sim.size()));
    QVERIFY(link->counters().rtt_ms >= 0.0);
  }

  void a_150_ms_stall_is_survived_with_the_default_options() {
    // The target freezes for 150 ms mid-run (the document says the host tolerates stalls): with the
    // default LinkOptions the run goes on and completes with every sample. The old 60 ms silence
    // timeout dropped the link here.
    QCOMPARE(fx->start({QStringLiteral("--speed"), QStringLiteral("4"), QStringLiteral("--stall-ms-at"),
                        QStringLiteral("200:150")}),
             QString());
    make_link();
    QVERIFY(connect_link(LinkOptions{}));
    QSignalSpy finished(link.get(), &TargetLink::run_finished);
    link->start_run(run_request(paper()));
    QTRY_VERIFY_WITH_TIMEOUT(!finished.isEmpty(), 20000);
    const auto summary = finished.takeFirst().at(0).value<RunSummary>();
    QCOMPARE(summary.end, QStringLiteral("completed"));
    QVERIFY(summary.complete());
    QCOMPARE(summary.samples, std::uint64_t{10000});
    QVERIFY2(link->counters().rx_gap_max_ms >= 140.0,
             qPrintable(QString::number(link->counters().rx_gap_max_ms)));
    QCOMPARE(link->state(), LinkState::ready);
  }

  void schema_mismatch_is_refused() {
    QCOMPARE(fx->start(), QString());
    link = std::make_unique<TargetLink>();
    QSignalSpy states(link.get(), &TargetLink::state_changed);
    LinkOptions o;
    o.schema_hash_override = protocol::schema_hash() ^ 0x5A5A5A5Au;
    o.auto_reconnect = true;  // a refusal must not be retried
    QVERIFY(!connect_link(o));
    QCOMPARE(link->state(), LinkState::disconnected);
    const QString reason = states.last().at(1).toString();
    QVERIFY2(reason.contains(QStringLiteral("schema")), qPrintable(reason));
    QTest::qWait(500);
    QCOMPARE(link->state(), LinkState::disconnected);
  }

  void corrupted_bytes_are_counted_and_never_delivered() {
    QCOMPARE(fx->start({QStringLiteral("--speed"), QStringLiteral("4"), QStringLiteral("--corrupt-bytes"),
                        QStringLiteral("1"), QStringLiteral("--seed"), QStringLiteral("7")}),
             QString());
    make_link();
    LinkOptions o;
    o.handshake_timeout_ms = 30000;  // HELLO and the channel header must get through uncorrupted once
    o.request_retries = 40;
    o.silence_timeout_ms = 500;
    QVERIFY(connect_link(o));
    const model::Scenario s = paper();
    QSignalSpy started(link.get(), &TargetLink::run_started);
    RunRequest r = run_request(s);
    r.samples_per_frame = 2;  // short frames: about 30 % of them get through 1 % byte corruption
    link->start_run(r);
    QTRY_VERIFY_WITH_TIMEOUT(started.size() == 1, 20000);
    // The run takes 0.5 s at 4x; its closing STATUS may itself be corrupted, so wait for the
    // telemetry to stop rather than for the state.
    std::uint64_t seen = 0;
    do {
      seen = rx.samples();
      QTest::qWait(700);
    } while (rx.samples() != seen || seen == 0);
    if (link->state() == LinkState::running) {
      QSignalSpy finished(link.get(), &TargetLink::run_finished);
      link->stop_run();
      QTRY_VERIFY_WITH_TIMEOUT(link->state() != LinkState::running, 20000);
    }
    const auto& c = link->counters();
    qInfo("bytes %llu frames %llu crc %llu length %llu resyncs %llu lost %llu delivered samples %llu",
          (unsigned long long)c.bytes_rx, (unsigned long long)c.frames, (unsigned long long)c.crc_errors,
          (unsigned long long)c.length_errors, (unsigned long long)c.resyncs,
          (unsigned long long)c.lost_frames, (unsigned long long)rx.samples());
    QVERIFY(c.crc_errors + c.length_errors > 100);
    QVERIFY(c.resyncs > 100);
    QVERIFY(c.lost_frames > 100);
    QVERIFY(rx.samples() > 1000);
    // Every delivered frame is valid: consistent numbering, and its data is the simulation's.
    std::uint64_t tick0 = 0;
    bool have0 = false;
    for (const auto& b : rx.blocks) {
      QCOMPARE(b.sample_count, 2);
      QCOMPARE(b.channel_count, 12);
      const std::uint64_t implied0 = b.first_tick - 2ull * b.sequence;
      if (!have0) tick0 = implied0;
      have0 = true;
      QCOMPARE(implied0, tick0);
    }
    QCOMPARE(compare_with(simulate(s), tick0), rx.samples());
  }

  void target_killed_mid_run_then_reconnect() {
    // A 4 s run: the kill at 1.4 s stays mid-run even when a loaded machine delays the host's reading.
    QCOMPARE(fx->start({QStringLiteral("--set"), QStringLiteral("sim.duration_s=4")}), QString());
    make_link();
    LinkOptions o;
    o.auto_reconnect = true;
    QVERIFY(connect_link(o));
    RunRequest r = run_request(paper());
    r.recording_path = fx->dir() + QStringLiteral("/recording.csv");
    QSignalSpy states(link.get(), &TargetLink::state_changed);
    link->start_run(r);
    QTRY_VERIFY_WITH_TIMEOUT(rx.samples() >= 7000, 10000);  // 1.4 s of a real-time run
    QVERIFY2(link->state() == LinkState::running, describe(link->state()));

    fx->kill_target();
    const qint64 killed_ms = link->now_ms();
    // What is on disk now, before the host has even noticed (a copy: parsing here would delay the
    // event loop and so the detection measured below).
    const QString snapshot = fx->dir() + QStringLiteral("/snapshot.csv");
    QVERIFY(QFile::copy(r.recording_path, snapshot));
    std::uint64_t old_samples = 0;
    for (qsizetype i = 0; i < rx.blocks.size(); ++i)
      if (rx.arrival_ms[i] < killed_ms - 1000)
        old_samples += static_cast<std::uint64_t>(rx.blocks[i].sample_count);

    // Timed by a slot (QTRY_* polls only every 50 ms).
    qint64 down_ms = -1;
    QObject scope;  // the connection ends with this block
    connect(link.get(), &TargetLink::state_changed, &scope, [&](LinkState st, const QString&) {
      if (st == LinkState::disconnected && down_ms < 0) down_ms = link->now_ms();
    });
    QTRY_VERIFY_WITH_TIMEOUT(down_ms >= 0, 2000);
    const qint64 noticed_ms = down_ms - killed_ms;
    qInfo("disconnect noticed %lld ms after the kill", static_cast<long long>(noticed_ms));
    // TCP: the closed socket, at once; a pty (socat keeps it open): the silence timeout, 500 ms by
    // default. A run must end within 1 s of the link falling silent.
    QVERIFY2(noticed_ms <= 1000, qPrintable(QString::number(noticed_ms)));

    // Everything older than a second was on disk before the disconnect, and it parses.
    Recording rec;
    QString err;
    QVERIFY2(read_recording(snapshot, rec, err), qPrintable(err));
    QVERIFY2(rec.ticks.size() >= old_samples,
             qPrintable(QStringLiteral("%1 rows on disk, %2 samples older than 1 s")
                            .arg(rec.ticks.size())
                            .arg(old_samples)));
    QVERIFY(old_samples > 1000);
    QCOMPARE(rec.channels.size(), std::size_t{12});
    // After the disconnect the recording is complete and parses.
    QVERIFY2(read_recording(r.recording_path, rec, err), qPrintable(err));
    QCOMPARE(rec.ticks.size(), static_cast<std::size_t>(rx.samples()));
    QVERIFY(!rec.truncated_last_line);

    // The target comes back: the link reconnects by itself.
    QCOMPARE(fx->start(), QString());
    QTRY_VERIFY_WITH_TIMEOUT(link->state() == LinkState::ready, 10000);
  }

  void heartbeats_stopped_trip_the_watchdog() {
    QCOMPARE(fx->start(), QString());
    make_link();
    LinkOptions o;
    o.silence_timeout_ms = 1000;  // after the fault the target is quiet: keep the link up to see it
    QVERIFY(connect_link(o));
    QSignalSpy states(link.get(), &TargetLink::state_changed);
    link->start_run(run_request(paper()));
    QTRY_VERIFY_WITH_TIMEOUT(rx.samples() >= 1500, 10000);
    link->set_heartbeats_enabled(false);
    const qint64 last_hb = link->last_heartbeat_sent_ms();
    QTRY_VERIFY_WITH_TIMEOUT(link->state() == LinkState::faulted, 3000);
    QVERIFY2(states.last().at(1).toString().contains(QStringLiteral("heartbeat")),
             qPrintable(states.last().at(1).toString()));
    const int iq = channel(*link, "i_qse_ref");
    QVERIFY(iq >= 0);
    // The block holding the first sample from which i*_qse stays exactly zero to the end.
    qsizetype zero_from = -1;
    for (qsizetype i = rx.blocks.size() - 1; i >= 0 && zero_from == -1; --i) {
      const auto& b = rx.blocks[i];
      for (int k = b.sample_count - 1; k >= 0; --k)
        if (b.value(k, iq) != 0.0) {
          zero_from = k == b.sample_count - 1 ? i + 1 : i;
          break;
        }
    }
    QVERIFY2(zero_from >= 0 && zero_from < rx.blocks.size(), "i*_qse never reached zero");
    // It got there by a ramp: over the last 10 ms (50 samples) |i*_qse| never grows.
    QVector<double> tail;
    for (const auto& b : rx.blocks)
      for (int k = 0; k < b.sample_count; ++k) tail.push_back(std::abs(b.value(k, iq)));
    tail = tail.mid(tail.size() - 50);
    for (qsizetype k = 1; k < tail.size(); ++k) QVERIFY2(tail[k] <= tail[k - 1] + 1e-6, "not a ramp to zero");
    QVERIFY(tail.front() > 0.0);
    const qint64 zero_after_ms = rx.arrival_ms[zero_from] - last_hb;
    qInfo("i*_qse at zero %lld ms after the last heartbeat", static_cast<long long>(zero_after_ms));
    // 200 ms of watchdog + the 10 ms ramp + delivery; a loaded machine delays the delivery (360 ms
    // seen with two builds beside), so the bound only catches a watchdog that does not trip in time.
    QVERIFY2(zero_after_ms <= 1000, qPrintable(QString::number(zero_after_ms)));
    QVERIFY(zero_after_ms >= 150);  // and not before the 200 ms watchdog time (minus a heartbeat period)
    link->set_heartbeats_enabled(true);
    link->stop_run();  // acknowledges the fault
    QTRY_VERIFY_WITH_TIMEOUT(link->state() == LinkState::ready, 3000);
  }

  void out_of_range_write_is_refused_and_changes_nothing() {
    QCOMPARE(fx->start(), QString());
    link = std::make_unique<TargetLink>();
    QVERIFY(connect_link());
    const auto W = id_of("hosm_W");
    const auto lambda = id_of("hosm_lambda");
    QSignalSpy reads(link.get(), &TargetLink::params_read);
    link->read_params({W, lambda});
    QTRY_VERIFY_WITH_TIMEOUT(!reads.isEmpty(), 5000);
    const auto before = reads.takeFirst().at(0).value<QVector<ParamAssignment>>();
    QCOMPARE(before.size(), 2);

    // Refused locally: nothing is sent.
    const auto tx_before = link->counters().bytes_tx;
    UploadResult r = upload({{lambda, 0.3}, {W, 1e9}});
    QVERIFY(!r.ok);
    QVERIFY2(
        r.message.contains(QStringLiteral("hosm_W")) && r.message.contains(QStringLiteral("nothing sent")),
        qPrintable(r.message));
    QVERIFY(link->counters().bytes_tx - tx_before < 100);  // heartbeats only

    // Sent anyway: the target refuses with its code, the value written before it is restored.
    r = upload({{lambda, 0.3}, {W, 1e9}}, false);
    QVERIFY(!r.ok);
    QVERIFY(r.refused.has_value());
    QCOMPARE(*r.refused, protocol::ParamStatus::above_max);
    QVERIFY2(r.message.contains(QStringLiteral("hosm_W")) && r.message.contains(QStringLiteral("above")),
             qPrintable(r.message));
    QVERIFY(r.rolled_back);
    link->read_params({W, lambda});
    QTRY_VERIFY_WITH_TIMEOUT(!reads.isEmpty(), 5000);
    const auto after = reads.takeFirst().at(0).value<QVector<ParamAssignment>>();
    QCOMPARE(after.size(), 2);
    QCOMPARE(after[0].value, before[0].value);
    QCOMPARE(after[1].value, before[1].value);
  }
};

QTEST_GUILESS_MAIN(TestLink)
#include "test_link.moc"
