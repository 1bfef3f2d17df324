// The virtual target smc-target as a process, driven by a plain POSIX client speaking smc_protocol:
// over TCP (--tcp 0 --speed 4) the paper run arrives complete (no sequence gap, 10 000 samples) and
// equal to the same scenario simulated in-process; with --corrupt-bytes 1 the decoder counts the
// damage and every frame it delivers decodes and is right; a run without heartbeats faults; a stall
// freezes the target without losing frames; --close-after-ms exits with code 3; and a run over a
// socat pty pair (skipped when socat is not installed).
#include <tuple>

#include "smc_target_client.h"

using namespace smc_target_test;

class TestSmcTarget : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QVERIFY(reference_run().size() == 10000); }

  void paperRunOverTcpMatchesSimulation() {
    TcpTarget target;
    QCOMPARE(target.open({"--speed", "4"}), QString());
    auto [p, c, h, th] = std::tie(target.p, *target.c, target.h, target.th);
    QCOMPARE(h.role, Role::target);
    QCOMPARE(h.tick_Hz, 5000u);
    QCOMPARE(h.schema_hash, schema_hash());
    QVERIFY(h.firmware_id.view().starts_with("smc-target "));
    QCOMPARE(th.channel_count, std::uint8_t{12});
    for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
      QCOMPARE(QByteArray(th.channels[ch].name.c_str()), QByteArray(kChannels[ch]));
      QCOMPARE(th.channels[ch].scale, 1.0f);
    }
    QCOMPARE(QByteArray(th.channels[9].unit.c_str()), QByteArray("rad/s"));  // s

    QCOMPARE(write_gain(c, kGainW), ParamStatus::ok);
    ParamValue v;
    ParamId fi{};
    QVERIFY(find_param("f_current_Hz", fi));
    QVERIFY(c.send(ParamWrite{fi, 20000.0}));
    QVERIFY(c.wait_for(v, 2000));
    QCOMPARE(v.status, ParamStatus::read_only);
    QCOMPARE(v.value, 10000.0);

    const double cpu0 = cpu_seconds(p.proc.processId());
    const auto t0 = Clock::now();
    const RunResult r = run(c, StartRun{1, 0, 0});
    const long wall_ms = ms_since(t0);
    const double cpu_s = cpu_seconds(p.proc.processId()) - cpu0;
    QCOMPARE(r.start.result, CommandResult::ok);
    QCOMPARE(r.start.state, TargetState::running);
    QVERIFY(r.ended);
    QCOMPARE(r.end.state, TargetState::idle);
    QCOMPARE(r.end.fault, FaultCode::none);
    QCOMPARE(r.seq.lost(), std::uint64_t{0});
    QCOMPARE(r.seq.out_of_order(), std::uint64_t{0});
    QCOMPARE(r.undecodable, std::uint64_t{0});
    QCOMPARE(r.unexpected, std::uint64_t{0});
    QVERIFY(!r.frames.empty());
    QCOMPARE(r.frames.front().sequence, 0u);
    QCOMPARE(r.frames.front().tick, r.start.tick);  // the run's first tick is its first sample
    std::uint64_t next_tick = r.start.tick;
    for (const auto& t : r.frames) {
      QCOMPARE(t.tick, next_tick);
      QCOMPARE(t.decimation, std::uint16_t{1});
      next_tick += t.sample_count;
    }
    QString why;
    QCOMPARE(compare_with_reference(r, r.start.tick, why), std::size_t{10000});
    QVERIFY2(why.isEmpty(), qPrintable(why));
    // 2 s simulated at speed 4: about 0.5 s of wall time (generous bounds for a loaded machine).
    QVERIFY2(wall_ms >= 450 && wall_ms < 5000, qPrintable(QString::number(wall_ms)));
    qInfo("paper run at speed 4: %zu frames, 10000 samples in %ld ms wall, smc-target CPU %.0f %% of a core",
          r.frames.size(), wall_ms, 100.0 * cpu_s * 1000.0 / static_cast<double>(wall_ms));
    QCOMPARE(p.stop(), 0);
  }

  void realTimeAtSpeed1() {
    TcpTarget target;
    QCOMPARE(target.open({}), QString());
    auto [p, c, h, th] = std::tie(target.p, *target.c, target.h, target.th);
    QCOMPARE(write_gain(c, kGainW), ParamStatus::ok);
    const qint64 pid = p.proc.processId();
    double cpu0 = cpu_seconds(pid);
    QTest::qWait(500);
    const double idle_pct = 100.0 * (cpu_seconds(pid) - cpu0) / 0.5;
    cpu0 = cpu_seconds(pid);
    const auto t0 = Clock::now();
    const RunResult r = run(c, StartRun{1, 0, 5000});  // 1 s simulated
    const long wall_ms = ms_since(t0);
    const double run_pct = 100.0 * (cpu_seconds(pid) - cpu0) * 1000.0 / static_cast<double>(wall_ms);
    QVERIFY(r.ended);
    QCOMPARE(r.end.state, TargetState::idle);
    QCOMPARE(r.seq.lost(), std::uint64_t{0});
    QString why;
    QCOMPARE(compare_with_reference(r, r.start.tick, why), std::size_t{5000});
    QVERIFY2(why.isEmpty(), qPrintable(why));
    // Real time: 1 s of simulated time takes about 1 s of wall time (less at most the 50 ms catch-up).
    QVERIFY2(wall_ms >= 900 && wall_ms < 3000, qPrintable(QString::number(wall_ms)));
    qInfo("speed 1: 5000 samples in %ld ms wall; smc-target CPU %.1f %% of a core running, %.1f %% idle",
          wall_ms, run_pct, idle_pct);
    QCOMPARE(p.stop(), 0);
  }

  void corruptedBytesAreCaught() {
    TcpTarget target;
    QCOMPARE(target.open({"--speed", "4", "--corrupt-bytes", "1", "--seed", "7"}), QString());
    auto [p, c, h, th] = std::tie(target.p, *target.c, target.h, target.th);
    QCOMPARE(th.channel_count, std::uint8_t{12});
    QCOMPARE(write_gain(c, kGainW), ParamStatus::ok);
    // One sample per frame (74 bytes): about half survive 1 % byte corruption; 1034-byte frames would not.
    const RunResult r = run(c, StartRun{1, 1, 0});
    const auto& d = c.decoder.counters();
    QVERIFY(d.crc_errors + d.length_errors > 100);
    QCOMPARE(r.undecodable, std::uint64_t{0});
    QCOMPARE(r.unexpected, std::uint64_t{0});
    QVERIFY2(r.frames.size() > 3000 && r.frames.size() < 7000, qPrintable(QString::number(r.frames.size())));
    QVERIFY(r.seq.lost() > 3000);
    QVERIFY(r.seq.received() + r.seq.lost() <= 10000);
    QCOMPARE(r.seq.out_of_order(), std::uint64_t{0});
    for (const auto& t : r.frames)
      QCOMPARE(t.tick - t.sequence, r.frames.front().tick - r.frames.front().sequence);
    // The run start's STATUS may have been lost: the first frame's sequence and tick give the start.
    const std::uint64_t start_tick = r.frames.front().tick - r.frames.front().sequence;
    QString why;
    QCOMPARE(compare_with_reference(r, start_tick, why), r.frames.size());
    QVERIFY2(why.isEmpty(), qPrintable(why));
    qInfo("1 %% corruption: %zu of 10000 frames delivered, %llu lost, %llu CRC and %llu length errors",
          r.frames.size(), static_cast<unsigned long long>(r.seq.lost()),
          static_cast<unsigned long long>(d.crc_errors), static_cast<unsigned long long>(d.length_errors));
    QCOMPARE(p.stop(), 0);
  }

  void missingHeartbeatsFaultTheRun() {
    TcpTarget target;
    QCOMPARE(target.open({"--speed", "1"}), QString());
    auto [p, c, h, th] = std::tie(target.p, *target.c, target.h, target.th);
    const auto t0 = Clock::now();
    const RunResult r = run(c, StartRun{1, 0, 0}, false, 5000);
    const long wall_ms = ms_since(t0);
    QVERIFY(r.ended);
    QCOMPARE(r.end.state, TargetState::faulted);
    QCOMPARE(r.end.fault, FaultCode::heartbeat_timeout);
    QVERIFY2(wall_ms >= 200 && wall_ms < 2000, qPrintable(QString::number(wall_ms)));
    QCOMPARE(r.seq.lost(), std::uint64_t{0});
    // The last 50 ticks ramp i*_qse to zero: the final sample commands no torque.
    const Telemetry& last = r.frames.back();
    QCOMPARE(last.value(last.sample_count - 1, 6), 0.0f);
    // Faulted: START_RUN refused until CLEAR_FAULT acknowledges (STOP does not).
    c.frames.clear();
    QVERIFY(c.send(StartRun{}));
    Status s;
    QVERIFY(c.wait_for(s, 2000));
    QCOMPARE(s.result, CommandResult::faulted);
    QVERIFY(c.send(Stop{}));
    QVERIFY(c.wait_for(s, 2000));
    QCOMPARE(s.result, CommandResult::ok);
    QCOMPARE(s.state, TargetState::faulted);
    QVERIFY(c.send(ClearFault{}));
    QVERIFY(c.wait_for(s, 2000));
    QCOMPARE(s.result, CommandResult::ok);
    QCOMPARE(s.state, TargetState::idle);
    QCOMPARE(p.stop(), 0);
  }

  void stallFreezesWithoutLoss() {
    TcpTarget target;
    QCOMPARE(target.open({"--speed", "4", "--stall-ms-at", "100:400"}), QString());
    auto [p, c, h, th] = std::tie(target.p, *target.c, target.h, target.th);
    QCOMPARE(write_gain(c, kGainW), ParamStatus::ok);
    const RunResult r = run(c, StartRun{1, 0, 0});
    QVERIFY(r.ended);
    // Heartbeats sent during the stall are read first when it ends: the run goes on to completion.
    QCOMPARE(r.end.state, TargetState::idle);
    QCOMPARE(r.seq.lost(), std::uint64_t{0});
    QVERIFY2(r.longest_silence_ms >= 350, qPrintable(QString::number(r.longest_silence_ms)));
    QString why;
    QCOMPARE(compare_with_reference(r, r.start.tick, why), std::size_t{10000});
    QVERIFY2(why.isEmpty(), qPrintable(why));
    QCOMPARE(p.stop(), 0);
  }

  void closeAfterExitsWithCode3() {
    TcpTarget target;
    QCOMPARE(target.open({"--speed", "1", "--close-after-ms", "150"}), QString());
    auto [p, c, h, th] = std::tie(target.p, *target.c, target.h, target.th);
    const auto t0 = Clock::now();
    const RunResult r = run(c, StartRun{1, 0, 0}, true, 5000);
    const long wall_ms = ms_since(t0);
    QVERIFY(!r.ended);  // no STATUS: the link was cut mid-run
    QVERIFY(c.eof);
    QVERIFY(!r.frames.empty());
    QVERIFY2(wall_ms >= 150 && wall_ms < 3000, qPrintable(QString::number(wall_ms)));
    QVERIFY(p.proc.waitForFinished(5000));
    QCOMPARE(p.proc.exitStatus(), QProcess::NormalExit);
    QCOMPARE(p.proc.exitCode(), 3);
  }

  // Running (a zombie waiting for its new parent to reap it counts as gone).
  static bool alive(qint64 pid) {
    QFile f(QStringLiteral("/proc/%1/stat").arg(pid));
    if (!f.open(QIODevice::ReadOnly)) return false;
    const QByteArray st = f.readAll();
    const qsizetype close = st.lastIndexOf(')');
    return close > 0 && close + 2 < st.size() && st[close + 2] != 'Z' && st[close + 2] != 'X';
  }

  void exitsWithItsParent() {
    // A shell starts the target in the background, prints its pid and exits: the target must go too.
    QProcess sh;
    sh.start(QStringLiteral("/bin/sh"),
             {QStringLiteral("-c"),
              QStringLiteral("\"$0\" --tcp 0 --exit-with-parent 2>/dev/null & echo $!; sleep 0.5"),
              QStringLiteral(SMC_TARGET_PATH)});
    QVERIFY(sh.waitForFinished(5000));
    const qint64 pid = QString::fromUtf8(sh.readAllStandardOutput()).trimmed().toLongLong();
    QVERIFY(pid > 0);
    const auto t0 = Clock::now();
    while (alive(pid) && ms_since(t0) < 3000) QThread::msleep(10);
    QVERIFY2(!alive(pid), "smc-target outlived its parent");

    // Without the flag it stays (so the test above can fail): started the same way, then stopped.
    QProcess sh2;
    sh2.start(QStringLiteral("/bin/sh"),
              {QStringLiteral("-c"), QStringLiteral("\"$0\" --tcp 0 2>/dev/null & echo $!; sleep 0.5"),
               QStringLiteral(SMC_TARGET_PATH)});
    QVERIFY(sh2.waitForFinished(5000));
    const qint64 pid2 = QString::fromUtf8(sh2.readAllStandardOutput()).trimmed().toLongLong();
    QVERIFY(pid2 > 0);
    QThread::msleep(300);
    QVERIFY(alive(pid2));
    ::kill(static_cast<pid_t>(pid2), SIGTERM);
  }

  // Issue 11: the machine estimates a host writes (drive.est_*) are what the drive uses, and before
  // any write they read back as the plant's (--set plant.R_r_Ohm=2.1 reads est_R_r_Ohm = 2.1 + the
  // referred RrEXT, not the table's 1.578). The run equals a simulation with exactly those estimates
  // (sim.estimates_follow_plant = 0), which differs from one whose estimates follow the plant.
  void estimatesWrittenAreUsed() {
    TcpTarget target;
    QCOMPARE(target.open({"--speed", "8", "--set", "plant.R_r_Ohm=2.1"}), QString());
    auto [p, c, h, th] = std::tie(target.p, *target.c, target.h, target.th);
    smc::model::Scenario plant_following = smc::model::paper_scenario();
    plant_following.plant.R_r_Ohm = 2.1;
    const smc::control::DriveParams resolved = smc::model::effective_drive(plant_following);
    const auto read = [&c](const char* key, ParamValue& v) {
      ParamId id{};
      find_param(key, id);
      c.frames.clear();
      return c.send(ParamRead{id}) && c.wait_for(v, 2000) && v.id == id;
    };
    ParamValue v;
    QVERIFY(read("est_R_r_Ohm", v));
    QCOMPARE(v.value, static_cast<double>(resolved.est_R_r_Ohm));
    QVERIFY(read("est_L_m_H", v));
    QCOMPARE(v.value, static_cast<double>(resolved.est_L_m_H));

    // Detune the slip gain and the magnetising inductance; each write reads back what was written.
    constexpr double kRr = 1.2, kLm = 0.07;
    for (const auto& [key, value] : {std::pair{"est_R_r_Ohm", kRr}, std::pair{"est_L_m_H", kLm}}) {
      ParamId id{};
      QVERIFY(find_param(key, id));
      c.frames.clear();
      QVERIFY(c.send(ParamWrite{id, value}));
      QVERIFY(c.wait_for(v, 2000));
      QCOMPARE(v.status, ParamStatus::ok);
      QCOMPARE(v.value, value);
      QVERIFY(read(key, v));
      QCOMPARE(v.value, value);
    }
    const RunResult r = run(c, StartRun{1, 0, 2500});  // half a simulated second
    QVERIFY(r.ended);
    QCOMPARE(r.end.state, TargetState::idle);
    QCOMPARE(r.seq.lost(), std::uint64_t{0});

    smc::model::Scenario detuned = plant_following;
    detuned.sim.estimates_follow_plant = 0.0;
    detuned.drive = resolved;
    detuned.drive.est_R_r_Ohm = kRr;
    detuned.drive.est_L_m_H = kLm;
    detuned.sim.duration_s = 0.5;
    plant_following.sim.duration_s = 0.5;
    const ChannelRun used = simulate_channels(detuned);
    const ChannelRun ignored = simulate_channels(plant_following);
    QString why;
    QCOMPARE(compare_with_reference(r, r.start.tick, why, used), std::size_t{2500});
    QVERIFY2(why.isEmpty(), qPrintable(why));
    // The check can fail: the run with the plant's estimates is another run.
    QVERIFY(compare_with_reference(r, r.start.tick, why, ignored) < 2500);
    qInfo("estimates ignored: %s", qPrintable(why));
    QCOMPARE(p.stop(), 0);
  }

  // Issue 11 (protocol 4): the host sets ident.* and starts a run; the target's drive runs the test
  // (here dc, two 50 ms levels, at rest and without flux), the run ends by itself after the test's
  // length (no duration_ticks), and its samples are the simulator's run of the same test.
  void identificationTestRunsOverTheLink() {
    TcpTarget target;
    QCOMPARE(target.open({"--speed", "8"}), QString());
    Client& c = *target.c;
    const auto write = [&c](const char* key, double value) {
      ParamId id{};
      if (!find_param(key, id)) return false;
      c.frames.clear();
      ParamValue v;
      return c.send(ParamWrite{id, value}) && c.wait_for(v, 2000) && v.status == ParamStatus::ok &&
             v.value == value;
    };
    QVERIFY(write("ident.test", 1.0));  // dc
    QVERIFY(write("ident.dc_step_s", 0.05));
    const RunResult r = run(c, StartRun{1, 0, 0});
    QVERIFY(r.ended);
    QCOMPARE(r.end.state, TargetState::idle);
    QCOMPARE(r.end.fault, FaultCode::none);
    QCOMPARE(r.seq.lost(), std::uint64_t{0});
    smc::model::Scenario s = smc::model::paper_scenario();
    s.ident.test = static_cast<smc::control::real_t>(smc::control::IdentTest::dc);
    s.ident.dc_step_s = 0.05;
    s.sim.duration_s = static_cast<double>(smc::control::ident_duration_s(s.ident));
    s.sim.initially_fluxed = 0.0;
    const ChannelRun ref = simulate_channels(s);
    QCOMPARE(ref.size(), std::size_t{500});
    QString why;
    QCOMPARE(compare_with_reference(r, r.start.tick, why, ref), ref.size());
    QVERIFY2(why.isEmpty(), qPrintable(why));
    // The test is what ran: i*_dse at the second level drives i_dse to 8 A (channel 8).
    const auto& last = r.frames.back();
    QVERIFY(std::abs(last.value(last.sample_count - 1, 8) - 8.0) < 0.1);
    // The test was that run's: the target set ident.test back to none, so the next run is the paper
    // run again, as long as its scenario.
    ParamId test{};
    QVERIFY(find_param("ident.test", test));
    c.frames.clear();
    ParamValue held;
    QVERIFY(c.send(ParamRead{test}) && c.wait_for(held, 2000));
    QCOMPARE(held.value, 0.0);
    QVERIFY(write("hosm_W", kGainW));
    const RunResult normal = run(c, StartRun{1, 0, 0});
    QVERIFY(normal.ended);
    QCOMPARE(compare_with_reference(normal, normal.start.tick, why), reference_run().size());
    QCOMPARE(target.p.stop(), 0);
  }

  void serialRunOverPty() {
    const QString socat = QStandardPaths::findExecutable("socat");
    if (socat.isEmpty())
      QSKIP("socat is not installed (scripts/deps.sh installs it): no pty pair for the serial test");
    QProcess pair;
    pair.start(socat, {"-d", "-d", "pty,raw,echo=0", "pty,raw,echo=0"});
    QVERIFY(pair.waitForStarted(5000));
    QString log;
    QStringList ptys;
    static const QRegularExpression pty(R"(PTY is (\S+))");
    const auto t0 = Clock::now();
    while (ptys.size() < 2 && ms_since(t0) < 5000) {
      pair.waitForReadyRead(100);
      log += QString::fromUtf8(pair.readAllStandardError());
      ptys.clear();
      for (auto it = pty.globalMatch(log); it.hasNext();) ptys << it.next().captured(1);
    }
    QVERIFY2(ptys.size() == 2, qPrintable(log));
    {
      TargetProcess p;
      const QString where = p.start({"--serial", ptys[0], "--speed", "4"});
      QVERIFY2(where == ptys[0], qPrintable(p.err));
      const int fd = ::open(ptys[1].toLocal8Bit().constData(), O_RDWR | O_NOCTTY | O_NONBLOCK);
      QVERIFY(fd >= 0);
      termios t{};
      QCOMPARE(tcgetattr(fd, &t), 0);
      cfmakeraw(&t);
      QCOMPARE(tcsetattr(fd, TCSANOW, &t), 0);
      Client c(fd);
      Hello h;
      TelemetryHeader th;
      QVERIFY(c.handshake(h, th));
      QCOMPARE(h.tick_Hz, 5000u);
      QCOMPARE(write_gain(c, kGainW), ParamStatus::ok);
      const RunResult r = run(c, StartRun{1, 0, 2500});  // half a simulated second
      QVERIFY(r.ended);
      QCOMPARE(r.end.state, TargetState::idle);
      QCOMPARE(r.seq.lost(), std::uint64_t{0});
      QString why;
      QCOMPARE(compare_with_reference(r, r.start.tick, why), std::size_t{2500});
      QVERIFY2(why.isEmpty(), qPrintable(why));
      QCOMPARE(p.stop(), 0);
    }
    pair.terminate();
    pair.waitForFinished(3000);
  }
};

QTEST_GUILESS_MAIN(TestSmcTarget)
#include "test_smc_target.moc"
