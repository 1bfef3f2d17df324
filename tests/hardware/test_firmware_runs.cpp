// The drive on the emulated Cortex-M4F: the firmware (scripts/qemu-target, firmware option
// --duration-ms 400) runs control::Drive and the on-target plant (the sixth-order machine with core
// loss and friction, single precision) in its control interrupt. Checked against the host's
// double-precision simulation of the same run:
//   * an on-target run arrives with no sequence gap, every sample, and its max |theta_err| within 2 %
//     of the simulation's (the bound; measured: a few parts per million);
//   * heartbeats withheld: i*_qse is exactly zero within 250 ms of the run's start and the run ends
//     faulted, heartbeat_timeout (the drive's watchdog: 200 ms, then a 10 ms ramp);
//   * processor-in-the-loop (the host's plant, the target's float drive, lock-step per tick) agrees
//     with the all-host simulation within the float tolerance derived at kPil* below.
#include <algorithm>
#include <cmath>

#include "app/pil_client.h"
#include "model/sinks.h"
#include "qemu_target.h"
#include "smc_target_client.h"

using namespace smc_target_test;

namespace {

constexpr double kDuration_s = 0.4;
constexpr std::size_t kThetaErr = 4, kIqRef = 6;  // channel indices (kChannels)

// The host simulation of the paper run with the given controller and duration.
std::vector<smc::model::Sample> host_run(smc::control::ControllerKind kind, double duration_s) {
  auto s = smc::model::paper_scenario(kind);
  s.sim.duration_s = duration_s;
  smc::model::ClosedLoop loop(s);
  smc::model::RecorderSink rec;
  loop.run(rec);
  return rec.samples;
}

// PIL tolerance, from single-precision rounding (eps = 2^-24 = 6e-8) over a run of N = 200 ticks:
// each tick rounds the drive's integrators (super-twisting u1, the PI current loops) a few times
// (k <= 10), so the relative error grows at most N k eps = 1.2e-4; on |i*_qse| <= 9 A that is
// 1.1e-3 A. The current difference acts as a torque difference Kt di (Kt = 1.5 p Lm^2/Lr i*_dse =
// 1.54 N m/A) on J = 0.06 kg m^2 over T = 0.02 s: |d theta| <= Kt di T^2 / (2 J) = 1.1e-5 rad.
// Bounds with a factor 2 of margin:
constexpr double kPilDuration_s = 0.02;
constexpr double kPilMaxDi_A = 2e-3;
constexpr double kPilMaxDtheta_rad = 2e-5;

class PilCapture final : public smc::model::SampleSink {
 public:
  void on_sample(const smc::model::Sample& s) override { samples.push_back(s); }
  std::vector<smc::model::Sample> samples;
};

}  // namespace

class TestFirmwareRuns : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    where_ = target_.start({"--duration-ms", "400"});
    QVERIFY2(!where_.isEmpty(), qPrintable(target_.err));
    client_ = std::make_unique<Client>(Client::connect_tcp(where_.section(':', -1).toInt()));
    QVERIFY(client_->fd_ >= 0);
    Hello h;
    TelemetryHeader th;
    QVERIFY(client_->handshake(h, th));
    QVERIFY(QString::fromLatin1(h.firmware_id.c_str()).startsWith("smc-firmware"));
  }

  void onTargetRunTracksTheSimulation() {
    const RunResult r = run(*client_, StartRun{4, 0, 0}, true, 20000);
    QVERIFY(r.ended);
    QCOMPARE(r.start.result, CommandResult::ok);
    QCOMPARE(r.end.state, TargetState::idle);  // completed
    QCOMPARE(r.seq.lost(), std::uint64_t{0});
    QCOMPARE(r.undecodable, std::uint64_t{0});
    const auto host = host_run(smc::control::ControllerKind::hosm, kDuration_s);
    std::size_t n = 0;
    double target_max = 0, di_max = 0, dth_max = 0;
    for (const auto& t : r.frames)
      for (std::size_t i = 0; i < t.sample_count; ++i, ++n) {
        const std::size_t k = static_cast<std::size_t>(t.tick + i * t.decimation - r.start.tick);
        QVERIFY(k < host.size());
        target_max = std::max(target_max, std::abs(static_cast<double>(t.value(i, kThetaErr))));
        dth_max = std::max(dth_max, std::abs(t.value(i, kThetaErr) - host[k].theta_err_rad));
        di_max = std::max(di_max, std::abs(t.value(i, kIqRef) - host[k].i_qse_ref_A));
      }
    QCOMPARE(n, host.size() / 4);  // every 4th position tick, none missing
    double host_max = 0;
    for (const auto& s : host) host_max = std::max(host_max, std::abs(s.theta_err_rad));
    qInfo(
        "on-target run (%zu samples): max |theta_err| %.7f rad, host %.7f rad (%.2e relative); "
        "max |d theta_err| %.2e rad, max |d i*_qse| %.2e A",
        n, target_max, host_max, std::abs(target_max - host_max) / host_max, dth_max, di_max);
    QVERIFY(std::abs(target_max - host_max) <= 0.02 * host_max);
  }

  void heartbeatLossZerosTheCurrent() {
    // Decimation 5 keeps the UART (about 0.15 MB/s out of QEMU) far from full, so no frame is lost.
    const RunResult r = run(*client_, StartRun{5, 0, 0}, false, 20000);
    QVERIFY(r.ended);
    QCOMPARE(r.seq.lost(), std::uint64_t{0});
    QCOMPARE(r.end.state, TargetState::faulted);
    QCOMPARE(r.end.fault, FaultCode::heartbeat_timeout);
    // The drive trips after the ramp's zero-torque tick (then: no voltage at all): the run's end.
    const double end_s = static_cast<double>(r.end.tick - r.start.tick) / 5000.0;
    QVERIFY(!r.frames.empty());
    const Telemetry& last = r.frames.back();
    const float last_i = last.value(last.sample_count - 1, kIqRef);
    const float first_i = r.frames.front().value(0, kIqRef);
    qInfo(
        "no heartbeats: the run ended (i*_qse zero) %.1f ms after its start; i*_qse %.3f A at the "
        "start, %.4f A at the last sample sent",
        end_s * 1e3, static_cast<double>(first_i), static_cast<double>(last_i));
    QVERIFY(end_s > 0.2 && end_s <= 0.25);
    // The last sample sent is at most 4 ticks before the zero tick of the 50-tick ramp: at most 4/50 of
    // the command before the ramp (|i*_qse| <= i_q_limit = 15 A): 1.2 A.
    QVERIFY(std::abs(last_i) <= 1.2f);
    QVERIFY(client_->send(ClearFault{}));  // acknowledge the fault
    Status s;
    for (int k = 0; k < 10 && !(s.answers == 0x26 && s.state == TargetState::idle); ++k)
      QVERIFY(client_->wait_for(s, 2000));
    QCOMPARE(s.state, TargetState::idle);
  }

  // Issue 11 (protocol 4): an identification test set over the link runs on the MCU's drive - dc,
  // two 50 ms levels, started without flux - and ends by itself after 0.1 s (not the firmware's
  // 400 ms run); its d-axis current follows the host's double-precision run of the same test.
  void identificationTestRunsOnTheMcu() {
    Client& c = *client_;
    for (const auto& [key, value] : {std::pair{"ident.test", 1.0}, std::pair{"ident.dc_step_s", 0.05}}) {
      ParamId id{};
      QVERIFY(find_param(key, id));
      c.frames.clear();
      ParamValue v;
      QVERIFY(c.send(ParamWrite{id, value}) && c.wait_for(v, 2000));
      QCOMPARE(v.status, ParamStatus::ok);
      QCOMPARE(v.value, static_cast<double>(static_cast<float>(value)));
    }
    const RunResult r = run(c, StartRun{4, 0, 0}, true, 20000);
    QVERIFY(r.ended);
    QCOMPARE(r.end.state, TargetState::idle);  // completed
    QCOMPARE(r.seq.lost(), std::uint64_t{0});
    auto sc = smc::model::paper_scenario(smc::control::ControllerKind::hosm);
    sc.ident.test = static_cast<smc::control::real_t>(smc::control::IdentTest::dc);
    sc.ident.dc_step_s = 0.05;
    sc.sim.duration_s = static_cast<double>(smc::control::ident_duration_s(sc.ident));
    sc.sim.initially_fluxed = 0.0;
    smc::model::ClosedLoop loop(sc);
    smc::model::RecorderSink rec;
    loop.run(rec);
    constexpr std::size_t kIdse = 8;
    std::size_t n = 0;
    double di_max = 0;
    for (const auto& t : r.frames)
      for (std::size_t i = 0; i < t.sample_count; ++i, ++n) {
        const std::size_t k = static_cast<std::size_t>(t.tick + i * t.decimation - r.start.tick);
        QVERIFY(k < rec.samples.size());
        di_max = std::max(di_max, std::abs(t.value(i, kIdse) - rec.samples[k].i_dse_A));
      }
    QCOMPARE(n, rec.samples.size() / 4);  // 500 position ticks at decimation 4
    const Telemetry& last = r.frames.back();
    qInfo(
        "dc test on the MCU: %zu samples, i_dse %.4f A at the end (I2 = 8 A), max |d i_dse| %.2e A vs the "
        "host",
        n, static_cast<double>(last.value(last.sample_count - 1, kIdse)), di_max);
    QVERIFY(di_max < 0.01);
  }

  void pilRunAgreesWithTheHost() {
    client_.reset();  // the PIL client opens its own connection (QEMU takes one client at a time)
    smc::app::PilClient pil;
    QVERIFY2(pil.open(where_.toStdString()), pil.error().c_str());
    auto s = smc::model::paper_scenario(smc::control::ControllerKind::hosm);
    s.sim.duration_s = kPilDuration_s;
    QVERIFY2(pil.start(s), pil.error().c_str());
    PilCapture cap;
    smc::model::ClosedLoop loop(s);
    loop.set_remote_drive(&pil);
    const auto out = loop.run(cap);
    QVERIFY2(out.end == smc::model::RunOutcome::End::completed,
             out.fault ? out.fault->message.c_str() : "not completed");
    QVERIFY(pil.stop());
    const auto host = host_run(smc::control::ControllerKind::hosm, kPilDuration_s);
    QCOMPARE(cap.samples.size(), host.size());
    double dth = 0, di = 0;
    for (std::size_t k = 0; k < host.size(); ++k) {
      dth = std::max(dth, std::abs(cap.samples[k].theta_true_rad - host[k].theta_true_rad));
      di = std::max(di, std::abs(cap.samples[k].i_qse_ref_A - host[k].i_qse_ref_A));
    }
    qInfo("PIL %u steps: max |d theta| %.2e rad (bound %.0e), max |d i*_qse| %.2e A (bound %.0e)",
          pil.steps(), dth, kPilMaxDtheta_rad, di, kPilMaxDi_A);
    QVERIFY(dth <= kPilMaxDtheta_rad);
    QVERIFY(di <= kPilMaxDi_A);
  }

 private:
  QemuTarget target_;
  QString where_;
  std::unique_ptr<Client> client_;
};

QTEST_GUILESS_MAIN(TestFirmwareRuns)
#include "test_firmware_runs.moc"
