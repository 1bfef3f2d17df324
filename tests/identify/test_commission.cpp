// Commissioning (issue 11, section 0): the offsets and rotate tests run by the drive
// (ident.commission) on a simulated installation with one fault each, and the verdicts of
// identify/commission.h: the ideal installation passes every check; each fault gives its failing
// verdict with the measured value (the offset, the direction, the pole pairs, the lines); what
// terminal data cannot tell apart (a reversed encoder / swapped phases; lines / pole pairs when both
// explain the ratio) is inconclusive with both fixes; a compensated fault passes.
#include <QTest>
#include <cmath>
#include <functional>

#include "identify/commission.h"
#include "identify/identify.h"
#include "model/closed_loop.h"
#include "model/scenario_io.h"
#include "model/sinks.h"

using namespace smc;
using identify::CommissionCheck;
using identify::Verdict;

namespace {

// Both tests on `machine` (the told scenario changed by `faults`), checked as the user's scenario.
std::vector<CommissionCheck> commission(const model::Scenario& told, const std::vector<std::string>& faults) {
  model::Scenario machine = told;
  for (const auto& kv : faults)
    if (auto err = model::apply_scenario_override(machine, kv)) qFatal("%s", err->c_str());
  std::vector<CommissionCheck> out;
  for (const auto test : identify::kCommissionTests) {
    const model::Scenario s = identify::commission_test_scenario(told, test);
    model::ClosedLoop loop(identify::on_machine(s, machine));
    model::RecorderSink rec;
    const auto outcome = loop.run(rec);
    if (outcome.end != model::RunOutcome::End::completed) qFatal("a commissioning test did not complete");
    const auto run = identify::recorded_run_from_samples("sim", s, rec.samples);
    const auto c = test == control::CommissionTest::offsets ? identify::check_offsets(run)
                                                            : identify::check_rotation(run);
    out.insert(out.end(), c.begin(), c.end());
  }
  return out;
}

const CommissionCheck& check(const std::vector<CommissionCheck>& cs, const std::string& name) {
  for (const auto& c : cs)
    if (c.name == name) return c;
  qFatal("no check %s", name.c_str());
}

// Every check passes but those named in `not_pass`.
bool others_pass(const std::vector<CommissionCheck>& cs, const std::vector<std::string>& not_pass) {
  for (const auto& c : cs) {
    const bool listed = std::find(not_pass.begin(), not_pass.end(), c.name) != not_pass.end();
    if (!listed && c.verdict != Verdict::pass) {
      qWarning("%s: %s (%s)", c.name.c_str(), identify::verdict_name(c.verdict), c.message.c_str());
      return false;
    }
  }
  return true;
}

model::Scenario with_encoder(double lines) {
  model::Scenario s = model::paper_scenario();
  s.sensors.encoder_lines = lines;
  return s;
}

}  // namespace

class TestCommission : public QObject {
  Q_OBJECT
 private slots:
  void idealInstallationPassesEveryCheck() {
    for (const double lines : {0.0, 1024.0}) {
      const auto cs = commission(with_encoder(lines), {});
      QCOMPARE(cs.size(), std::size_t(6));
      QVERIFY(identify::all_pass(cs));
    }
  }

  void sensorOffsetsAreMeasuredPerPhase() {
    const auto cs =
        commission(with_encoder(1024), {"sensors.current_offset_a_A=-0.15", "sensors.current_offset_b_A=0.42",
                                        "sensors.current_offset_A=0.3"});  // common: invisible
    const auto& a = check(cs, "offset_a");
    const auto& b = check(cs, "offset_b");
    QCOMPARE(a.verdict, Verdict::fail);
    QCOMPARE(b.verdict, Verdict::fail);
    QVERIFY2(std::abs(a.measured + 0.15) < 1e-6, a.message.c_str());
    QVERIFY2(std::abs(b.measured - 0.42) < 1e-6, b.message.c_str());
    QVERIFY(b.message.find("set drive.i_offset_b_A = 0.420") != std::string::npos);
    QVERIFY(others_pass(cs, {"offset_a", "offset_b"}));
    // With the compensation the drive passes (and the rotation is unaffected).
    model::Scenario told = with_encoder(1024);
    told.drive.i_offset_a_A = -0.15;
    told.drive.i_offset_b_A = 0.42;
    QVERIFY(identify::all_pass(
        commission(told, {"sensors.current_offset_a_A=-0.15", "sensors.current_offset_b_A=0.42"})));
  }

  void reversedEncoderAndSwappedPhasesLookAlike() {
    for (const char* fault : {"sensors.encoder_direction=-1", "inverter.motor_phase_order=1"}) {
      const auto cs = commission(with_encoder(1024), {fault});
      const auto& d = check(cs, "encoder_direction");
      QCOMPARE(d.verdict, Verdict::fail);
      QCOMPARE(d.measured, -1.0);
      QVERIFY(d.message.find("drive.encoder_direction = -1") != std::string::npos);
      QVERIFY(d.message.find("drive.phase_order = acb") != std::string::npos);
      QCOMPARE(check(cs, "phase_order").verdict, Verdict::inconclusive);
      QVERIFY(others_pass(cs, {"encoder_direction", "phase_order"}));
    }
    // Either fix makes the installation pass.
    model::Scenario told = with_encoder(1024);
    told.drive.encoder_direction = -1;
    QVERIFY(identify::all_pass(commission(told, {"sensors.encoder_direction=-1"})));
    told = with_encoder(1024);
    told.drive.phase_order = 1;
    QVERIFY(identify::all_pass(commission(told, {"inverter.motor_phase_order=1"})));
  }

  void wrongPolePairsAreMeasured() {
    const auto cs = commission(with_encoder(1024), {"plant.pole_pairs=3"});
    const auto& p = check(cs, "pole_pairs");
    QCOMPARE(p.verdict, Verdict::fail);
    QCOMPARE(p.measured, 3.0);
    QCOMPARE(p.configured, 2.0);
    QVERIFY(p.message.find("drive.est_pole_pairs = 3") != std::string::npos);
    QVERIFY(others_pass(cs, {"pole_pairs"}));
  }

  void wrongEncoderLinesAreMeasured() {
    const auto cs = commission(with_encoder(1024), {"sensors.encoder_lines=1000"});
    const auto& l = check(cs, "encoder_lines");
    QCOMPARE(l.verdict, Verdict::fail);
    QCOMPARE(l.measured, 1000.0);
    QCOMPARE(l.configured, 1024.0);
    QVERIFY(l.message.find("drive.encoder_lines = 1000") != std::string::npos);
    QVERIFY(others_pass(cs, {"encoder_lines"}));
  }

  void linesAndPolePairsThatBothExplainTheRatioAreInconclusive() {
    // 1024 lines where 2048 are configured halve the ratio, as 4 pole pairs for 2 would.
    const auto cs = commission(with_encoder(2048), {"sensors.encoder_lines=1024"});
    QCOMPARE(check(cs, "encoder_lines").verdict, Verdict::inconclusive);
    QCOMPARE(check(cs, "pole_pairs").verdict, Verdict::inconclusive);
    QVERIFY(check(cs, "pole_pairs").message.find("cannot tell them apart") != std::string::npos);
  }

  void lockedShaftIsInconclusive() {
    // J so large the rotor hardly moves in the test: no verdict on the encoder.
    const auto cs = commission(with_encoder(1024), {"plant.J_kg_m2=100"});
    QCOMPARE(check(cs, "encoder_direction").verdict, Verdict::inconclusive);
    QVERIFY(check(cs, "encoder_direction").message.find("did not follow") != std::string::npos);
  }
};

QTEST_GUILESS_MAIN(TestCommission)
#include "test_commission.moc"
