// The identification engine (identify/): a simulated run is replayed exactly by its own plant; the
// fit recovers a perturbed plant (Rs +10 %, Rr +30 %, Lm -15 %, J x2, friction x1.5) it does not
// know from the paper's start; what cannot be identified is refused with a sentence that says why;
// recordings with missing or wrong columns are refused naming them; the identified scenario carries
// the estimates into drive.est_*.
#include <QTest>
#include <cmath>
#include <random>

#include "identify/identify.h"
#include "model/closed_loop.h"
#include "model/sensors.h"
#include "model/sinks.h"

using namespace smc;

namespace {

// The drive ran with the paper's estimates, on a plant that may differ: what a user's machine is.
model::Scenario run_scenario(const model::PlantParams& plant, double duration_s) {
  model::Scenario s = model::paper_scenario();
  s.drive = model::effective_drive(s);
  s.sim.estimates_follow_plant = 0.0;
  s.plant = plant;
  s.sim.duration_s = duration_s;
  return s;
}

std::vector<model::Sample> simulate(const model::Scenario& s) {
  model::ClosedLoop loop(s);
  model::RecorderSink rec;
  loop.run(rec);
  return rec.samples;
}

// The recording as the fit sees it: the scenario says the paper machine, the samples are the plant's.
identify::RecordedRun recording(const model::PlantParams& truth, double duration_s = 1.3) {
  model::Scenario told = run_scenario(model::PlantParams{}, duration_s);
  return identify::recorded_run_from_samples("sim", told, simulate(run_scenario(truth, duration_s)));
}

model::PlantParams perturbed() {
  model::PlantParams p;
  p.R_s_Ohm *= 1.1;
  p.R_r_Ohm *= 1.3;
  p.L_m_H *= 0.85;
  p.J_kg_m2 *= 2.0;
  p.F_c_N_m *= 1.5;
  p.F_v_N_m_s_per_rad *= 1.5;
  return p;
}

// The value of plant table key `key` ("plant.J_kg_m2") in `p`.
double plant_value(const model::PlantParams& p, const std::string& key) {
  for (const auto& row : model::plant_param_table())
    if (key == std::string("plant.") + row.spec.key) return p.*row.field;
  return std::nan("");
}

double rel_err(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

}  // namespace

class TestIdentify : public QObject {
  Q_OBJECT
 private slots:
  void replayReproducesTheRun() {
    const model::PlantParams truth = perturbed();
    const auto run = recording(truth, 0.5);
    QCOMPARE(run.rows(), std::size_t{2500});
    identify::ChannelData sim;
    std::string why;
    QVERIFY2(identify::replay_run(run, truth, sim, why), why.c_str());
    for (std::size_t c = 0; c < identify::kFitChannelCount; ++c)
      for (std::size_t i = 0; i < run.rows(); ++i)
        QVERIFY2(std::abs(sim[c][i] - run.measured[c][i]) <= 1e-9 * (1.0 + std::abs(run.measured[c][i])),
                 identify::kFitChannels[c]);
    // The replay is of the plant: the paper's plant does not reproduce it.
    QVERIFY(identify::replay_run(run, model::PlantParams{}, sim, why));
    QVERIFY(std::abs(sim[1][2000] - run.measured[1][2000]) > 0.1);
  }

  void fitRecoversAPerturbedPlant() {
    const model::PlantParams truth = perturbed();
    const std::vector<identify::RecordedRun> runs{recording(truth)};
    identify::IdentifyOptions o;
    o.fit = {"plant.R_s_Ohm", "plant.L_ls_H",  "plant.L_m_H",      "plant.R_r_Ohm",
             "plant.J_kg_m2", "plant.F_c_N_m", "F_v_N_m_s_per_rad"};
    auto r = identify::identify_plant(runs, model::PlantParams{}, o);
    QVERIFY2(std::holds_alternative<identify::IdentifyResult>(r),
             std::holds_alternative<std::string>(r) ? std::get<std::string>(r).c_str() : "");
    const auto& res = std::get<identify::IdentifyResult>(r);
    QCOMPARE(res.params.size(), o.fit.size());
    QVERIFY2(rel_err(res.plant.R_s_Ohm, truth.R_s_Ohm) < 1e-3,
             qPrintable(QString::number(res.plant.R_s_Ohm)));
    QVERIFY2(rel_err(res.plant.R_r_Ohm, truth.R_r_Ohm) < 1e-3,
             qPrintable(QString::number(res.plant.R_r_Ohm)));
    QVERIFY2(rel_err(res.plant.L_m_H, truth.L_m_H) < 1e-3, qPrintable(QString::number(res.plant.L_m_H)));
    QVERIFY2(rel_err(res.plant.J_kg_m2, truth.J_kg_m2) < 1e-3,
             qPrintable(QString::number(res.plant.J_kg_m2)));
    QVERIFY(rel_err(res.plant.L_ls_H, truth.L_ls_H) < 1e-3);
    QCOMPARE(res.plant.L_lr_H, res.plant.L_ls_H);  // tied at the start's ratio, 1
    for (std::size_t k = 0; k < res.params.size(); ++k) {
      QVERIFY(std::isfinite(res.params[k].standard_error) && res.params[k].standard_error > 0);
      QCOMPARE(res.correlation[k][k], 1.0);
      QVERIFY(!res.params[k].at_bound);
    }
    // The residuals fell by orders of magnitude from the start's.
    for (const auto& c : res.runs.front().channels) QVERIFY2(c.rms < 0.01 * c.initial_rms, c.channel.c_str());
    const auto has_note = [&](const char* text) {
      return std::any_of(res.notes.begin(), res.notes.end(),
                         [&](const std::string& n) { return n.find(text) != std::string::npos; });
    };
    QVERIFY(has_note("plant.L_lr_H follows plant.L_ls_H"));
    QVERIFY(has_note("plant.R_c_Ohm (core loss) is held"));

    // The identified scenario: the plant, and the drive's estimates from it (slip gain Rr^/Lr^).
    const model::Scenario next = identify::identified_scenario(model::paper_scenario(), res);
    QCOMPARE(next.plant.R_r_Ohm, res.plant.R_r_Ohm);
    QCOMPARE(static_cast<double>(next.drive.est_R_r_Ohm), model::effective_rotor_resistance_Ohm(res.plant));
    QCOMPARE(static_cast<double>(next.drive.est_L_m_H), res.plant.L_m_H);
    QVERIFY(model::validate_scenario(next).empty());
    const std::string json = identify::identified_json(res);
    QVERIFY(json.find("\"plant.R_r_Ohm\"") != std::string::npos);
    QVERIFY(json.find("\"standard_error\"") != std::string::npos);
  }

  // The four identification tests the drive runs (control/ident_sequence.h), shortened, on the
  // perturbed machine; one fit of all four recovers it from the paper's values.
  void identificationTestsRecoverThePlant() {
    model::Scenario base = model::paper_scenario();
    base.ident.ac_f1_Hz = 5;
    base.ident.ac_f2_Hz = 20;
    base.ident.ac_cycles = 2;
    base.ident.nl_speed2_rad_per_s = 40;
    base.ident.nl_hold_s = 0.2;
    base.ident.cd_accel_s = 0.2;
    base.ident.cd_coast_s = 0.3;
    const model::PlantParams truth = perturbed();
    std::vector<identify::RecordedRun> runs;
    for (const auto test : {control::IdentTest::dc, control::IdentTest::ac, control::IdentTest::no_load,
                            control::IdentTest::coast}) {
      const model::Scenario told = identify::ident_test_scenario(base, test);
      QVERIFY(model::validate_scenario(told).empty());
      model::Scenario machine = told;
      machine.plant = truth;
      const auto samples = simulate(identify::on_machine(told, machine));
      QCOMPARE(static_cast<double>(samples.size()), std::round(told.sim.duration_s * 5000));
      runs.push_back(identify::recorded_run_from_samples(told.name, told, samples));
    }
    // At rest (dc, ac) the shaft does not turn; the field-oriented tests turn it.
    QCOMPARE(runs[0].max_abs_omega(), 0.0);
    QCOMPARE(runs[1].max_abs_omega(), 0.0);
    QVERIFY(runs[2].max_abs_omega() > 35);
    identify::IdentifyOptions o;
    o.fit = {"R_s_Ohm", "L_ls_H", "L_m_H", "R_r_Ohm", "J_kg_m2", "F_c_N_m", "F_v_N_m_s_per_rad"};
    auto r = identify::identify_plant(runs, model::PlantParams{}, o);
    QVERIFY2(std::holds_alternative<identify::IdentifyResult>(r),
             std::holds_alternative<std::string>(r) ? std::get<std::string>(r).c_str() : "");
    const auto& p = std::get<identify::IdentifyResult>(r).plant;
    // The fit starts from the dc test's dv/di for Rs (not the paper's 0.55 Ohm).
    const auto& rs = std::get<identify::IdentifyResult>(r).params.front();
    qInfo("Rs from the dc test's levels: %.5g Ohm (machine %.5g)", rs.initial, truth.R_s_Ohm);
    QVERIFY2(rel_err(rs.initial, truth.R_s_Ohm) < 0.05, qPrintable(QString::number(rs.initial)));
    QVERIFY2(rel_err(p.R_s_Ohm, truth.R_s_Ohm) < 1e-3, qPrintable(QString::number(p.R_s_Ohm)));
    QVERIFY2(rel_err(p.R_r_Ohm, truth.R_r_Ohm) < 1e-3, qPrintable(QString::number(p.R_r_Ohm)));
    QVERIFY2(rel_err(p.L_m_H, truth.L_m_H) < 1e-3, qPrintable(QString::number(p.L_m_H)));
    QVERIFY2(rel_err(p.J_kg_m2, truth.J_kg_m2) < 1e-3, qPrintable(QString::number(p.J_kg_m2)));
    // The standstill tests alone give the electrical parameters (not the inertia).
    const std::vector<identify::RecordedRun> rest{runs[0], runs[1]};
    o.fit = {"R_s_Ohm", "L_ls_H", "L_m_H", "R_r_Ohm"};
    r = identify::identify_plant(rest, model::PlantParams{}, o);
    QVERIFY(std::holds_alternative<identify::IdentifyResult>(r));
    QVERIFY(rel_err(std::get<identify::IdentifyResult>(r).plant.R_r_Ohm, truth.R_r_Ohm) < 1e-3);
    o.fit = {"J_kg_m2"};
    QVERIFY(std::holds_alternative<std::string>(identify::identify_plant(rest, model::PlantParams{}, o)));
  }

  // The standstill tests on a machine behind a switching SVPWM inverter with 2 us dead time: a model
  // with the average inverter takes the dead time's drop (V_dc td f_pwm = 6 V against each phase
  // current) for resistance; the period-average model (inverter.mode pwm-average) has the drop, so
  // the fit recovers the electrical parameters.
  void deadTimeIsModelledByThePeriodAverage() {
    model::Scenario base = model::paper_scenario();
    base.ident.ac_f1_Hz = 5;
    base.ident.ac_f2_Hz = 20;
    base.ident.ac_cycles = 2;
    const model::PlantParams truth = perturbed();
    const std::vector<std::string> keys{"R_s_Ohm", "L_ls_H", "L_m_H", "R_r_Ohm"};
    double rs_err[3] = {0, 0, 0};
    for (const auto told_mode : {model::InverterMode::average, model::InverterMode::pwm_average}) {
      base.inverter.mode = static_cast<double>(told_mode);
      std::vector<identify::RecordedRun> runs;
      for (const auto test : {control::IdentTest::dc, control::IdentTest::ac}) {
        const model::Scenario told = identify::ident_test_scenario(base, test);
        model::Scenario machine = told;
        machine.plant = truth;
        machine.inverter.mode = static_cast<double>(model::InverterMode::pwm);
        machine.sim.rk4_step_s = 1e-5;
        runs.push_back(identify::recorded_run_from_samples(told.name, told,
                                                           simulate(identify::on_machine(told, machine))));
      }
      identify::IdentifyOptions o;
      o.fit = keys;
      const auto r = identify::identify_plant(runs, model::PlantParams{}, o);
      QVERIFY2(std::holds_alternative<identify::IdentifyResult>(r),
               std::holds_alternative<std::string>(r) ? std::get<std::string>(r).c_str() : "");
      const auto& p = std::get<identify::IdentifyResult>(r).plant;
      const int m = static_cast<int>(told_mode);
      rs_err[m] = rel_err(p.R_s_Ohm, truth.R_s_Ohm);
      qInfo("model %s: Rs %+.3g %%, Rr %+.3g %%, Lm %+.3g %%, Lls %+.3g %%",
            model::kInverterModeNames.names[m], 100 * (p.R_s_Ohm / truth.R_s_Ohm - 1),
            100 * (p.R_r_Ohm / truth.R_r_Ohm - 1), 100 * (p.L_m_H / truth.L_m_H - 1),
            100 * (p.L_ls_H / truth.L_ls_H - 1));
      if (told_mode == model::InverterMode::pwm_average) {
        QVERIFY2(rs_err[m] < 0.01, qPrintable(QString::number(p.R_s_Ohm)));
        QVERIFY2(rel_err(p.R_r_Ohm, truth.R_r_Ohm) < 0.02, qPrintable(QString::number(p.R_r_Ohm)));
        QVERIFY2(rel_err(p.L_m_H, truth.L_m_H) < 0.01, qPrintable(QString::number(p.L_m_H)));
      }
    }
    QVERIFY2(rs_err[0] > 0.2, qPrintable(QString::number(rs_err[0])));  // the average model cannot
  }

  // The mechanical tests on a machine with the pwm-average inverter, fitted with that model from half
  // the inertia: the replay's angle drifts open loop, and the dead-time drop's pattern in the currents
  // and voltages, locked to that wrong angle, stalled the fit (J 0.055 for 0.12, friction at its
  // bounds) until a first pass fitted J and friction on angle and speed alone.
  void mechanicalTestsConvergeThroughThePeriodAverage() {
    model::Scenario base = model::paper_scenario();
    base.inverter.mode = static_cast<double>(model::InverterMode::pwm_average);
    base.ident.nl_speed2_rad_per_s = 40;
    base.ident.nl_hold_s = 0.2;
    base.ident.cd_accel_s = 0.2;
    base.ident.cd_coast_s = 0.3;
    model::PlantParams truth;
    truth.J_kg_m2 = 0.12;
    truth.F_c_N_m *= 1.5;
    truth.F_v_N_m_s_per_rad *= 1.5;
    std::vector<identify::RecordedRun> runs;
    for (const auto test : {control::IdentTest::no_load, control::IdentTest::coast}) {
      const model::Scenario told = identify::ident_test_scenario(base, test);
      model::Scenario machine = told;
      machine.plant = truth;
      runs.push_back(identify::recorded_run_from_samples(told.name, told,
                                                         simulate(identify::on_machine(told, machine))));
    }
    identify::IdentifyOptions o;
    o.fit = {"J_kg_m2", "F_c_N_m", "F_v_N_m_s_per_rad"};
    const auto r = identify::identify_plant(runs, model::PlantParams{}, o);
    QVERIFY2(std::holds_alternative<identify::IdentifyResult>(r),
             std::holds_alternative<std::string>(r) ? std::get<std::string>(r).c_str() : "");
    const auto& p = std::get<identify::IdentifyResult>(r).plant;
    qInfo("pwm-average, from J = 0.06: J %.6g (0.12), Fc %.4g (%.4g), Fv %.4g (%.4g)", p.J_kg_m2, p.F_c_N_m,
          truth.F_c_N_m, p.F_v_N_m_s_per_rad, truth.F_v_N_m_s_per_rad);
    QVERIFY2(rel_err(p.J_kg_m2, truth.J_kg_m2) < 1e-3, qPrintable(QString::number(p.J_kg_m2)));
    QVERIFY2(rel_err(p.F_c_N_m, truth.F_c_N_m) < 1e-2, qPrintable(QString::number(p.F_c_N_m)));
    QVERIFY2(rel_err(p.F_v_N_m_s_per_rad, truth.F_v_N_m_s_per_rad) < 1e-2,
             qPrintable(QString::number(p.F_v_N_m_s_per_rad)));
  }

  // The four tests on the perturbed machine behind the switching SVPWM inverter (2 us dead time) with
  // quantised sensors (2048 lines, 12-bit ADC), fitted with the pwm-average model: the standstill
  // tests give the electrical keys first, the rotating ones then J (before the staged start the fit
  // ended in another minimum: J +7.8 %, Fc at 0, Lm +5 %).
  void switchingQuantisedMachineThroughThePeriodAverage() {
    model::Scenario base = model::paper_scenario();
    base.inverter.mode = static_cast<double>(model::InverterMode::pwm_average);
    base.sensors.encoder_lines = 2048;
    base.sensors.adc_bits = 12;
    // The speed the no_load test's loop acts on, filtered as a drive does: unfiltered, a count
    // (3.8 rad/s at 5 kHz) swings i*_qse by 23 A from tick to tick, the voltage sits at its limit,
    // and the current loops' conditional anti-windup makes the replay jump for any change of a
    // parameter (no derivative; the fit then lands anywhere).
    base.sensors.speed_filter_Hz = 100;
    base.ident.ac_f1_Hz = 5;
    base.ident.ac_f2_Hz = 20;
    base.ident.ac_cycles = 2;
    base.ident.nl_hold_s = 0.25;
    const model::PlantParams truth = perturbed();
    std::vector<identify::RecordedRun> runs;
    for (const auto test : {control::IdentTest::dc, control::IdentTest::ac, control::IdentTest::no_load,
                            control::IdentTest::coast}) {
      const model::Scenario told = identify::ident_test_scenario(base, test);
      model::Scenario machine = told;
      machine.plant = truth;
      machine.inverter.mode = static_cast<double>(model::InverterMode::pwm);
      runs.push_back(identify::recorded_run_from_samples(told.name, told,
                                                         simulate(identify::on_machine(told, machine))));
    }
    identify::IdentifyOptions o;
    o.fit = {"R_s_Ohm", "L_ls_H", "L_m_H", "R_r_Ohm", "J_kg_m2", "F_c_N_m", "F_v_N_m_s_per_rad"};
    const auto r = identify::identify_plant(runs, model::PlantParams{}, o);
    QVERIFY2(std::holds_alternative<identify::IdentifyResult>(r),
             std::holds_alternative<std::string>(r) ? std::get<std::string>(r).c_str() : "");
    const auto& res = std::get<identify::IdentifyResult>(r);
    const auto& p = res.plant;
    for (const auto& f : res.params)
      qInfo("%-26s %+8.3f %%  bound %.3g %% (correlated %.3g %%)", f.key.c_str(),
            100 * (f.value / plant_value(truth, f.key) - 1), 100 * f.crlb_relative,
            100 * f.crlb_correlated_relative);
    QVERIFY2(rel_err(p.R_s_Ohm, truth.R_s_Ohm) < 0.03, qPrintable(QString::number(p.R_s_Ohm)));
    QVERIFY2(rel_err(p.R_r_Ohm, truth.R_r_Ohm) < 0.03, qPrintable(QString::number(p.R_r_Ohm)));
    QVERIFY2(rel_err(p.L_m_H, truth.L_m_H) < 0.05, qPrintable(QString::number(p.L_m_H)));
    QVERIFY2(rel_err(p.J_kg_m2, truth.J_kg_m2) < 0.03, qPrintable(QString::number(p.J_kg_m2)));
    const auto limit_note = [](const identify::IdentifyResult& x) {
      return std::any_of(x.notes.begin(), x.notes.end(),
                         [](const std::string& n) { return n.find("at its limit") != std::string::npos; });
    };
    QVERIFY(!limit_note(res));
    // Unfiltered, the no_load test's voltage sits at the limit: the fit says so.
    base.sensors.speed_filter_Hz = 0;
    const model::Scenario told = identify::ident_test_scenario(base, control::IdentTest::no_load);
    model::Scenario machine = told;
    machine.plant = truth;
    const std::vector<identify::RecordedRun> chatter{
        identify::recorded_run_from_samples(told.name, told, simulate(identify::on_machine(told, machine)))};
    o.fit = {"J_kg_m2"};
    o.max_iterations = 2;
    const auto rc = identify::identify_plant(chatter, model::PlantParams{}, o);
    QVERIFY(std::holds_alternative<identify::IdentifyResult>(rc));
    QVERIFY(limit_note(std::get<identify::IdentifyResult>(rc)));
  }

  // With a quantised encoder the no_load test's speed loop acts on a speed that steps 3.8 rad/s a
  // count: the replay (ideal sensors) follows the recorded i*_qse, not its own speed loop, so with the
  // machine's plant it stays within a few counts of the recorded angle.
  void quantisedTestIsReplayedWithItsRecordedCommands() {
    model::Scenario base = model::paper_scenario();
    base.ident.nl_hold_s = 0.1;
    base.ident.nl_speed2_rad_per_s = 30;
    const model::Scenario told = identify::ident_test_scenario(base, control::IdentTest::no_load);
    model::Scenario machine = told;
    machine.plant = perturbed();
    machine.sensors.encoder_lines = 2048;
    machine.sensors.adc_bits = 12;
    const auto run =
        identify::recorded_run_from_samples("no_load", told, simulate(identify::on_machine(told, machine)));
    identify::ChannelData sim;
    std::string why;
    QVERIFY2(identify::replay_run(run, machine.plant, sim, why), why.c_str());
    double worst = 0;
    for (std::size_t i = 0; i < run.rows(); ++i)
      worst = std::max(worst, std::abs(sim[0][i] - run.measured[0][i]));
    const double count = model::encoder_count_rad(2048);
    qInfo("no_load, quantised sensors: largest |theta_replay - theta_recorded| = %.3g rad (%.3g counts)",
          worst, worst / count);
    QVERIFY2(worst < 20 * count, qPrintable(QString::number(worst / count)));
  }

  // The information bound against the spread of the estimates: the coast test's angle with white
  // Gaussian noise of a known standard deviation (the only channel), fitted for J and Fv at six noise
  // seeds; the bound is what an efficient estimator reaches, and least squares is efficient here.
  void boundMatchesTheSpreadOverNoiseSeeds() {
    model::Scenario base = model::paper_scenario();
    base.ident.cd_accel_s = 0.15;
    base.ident.cd_coast_s = 0.15;
    const model::Scenario told = identify::ident_test_scenario(base, control::IdentTest::coast);
    const auto clean = identify::recorded_run_from_samples("coast", told, simulate(told));
    const double sd_rad = 2e-3;  // about ten counts of a 2048-line encoder
    identify::IdentifyOptions o;
    o.fit = {"J_kg_m2", "F_v_N_m_s_per_rad"};
    o.configured_noise_sd[0] = sd_rad;
    model::PlantParams start;
    start.J_kg_m2 *= 1.1;
    std::vector<double> J;
    double bound = 0, bound_correlated = 0;
    for (unsigned seed = 1; seed <= 6; ++seed) {
      identify::RecordedRun run = clean;
      for (std::size_t c = 1; c < identify::kFitChannelCount; ++c) run.has[c] = false;
      std::mt19937 rng(seed);
      std::normal_distribution<double> noise(0.0, sd_rad);
      for (double& th : run.measured[0]) th += noise(rng);
      auto r = identify::identify_plant({run}, start, o);
      QVERIFY2(std::holds_alternative<identify::IdentifyResult>(r),
               std::holds_alternative<std::string>(r) ? std::get<std::string>(r).c_str() : "");
      const auto& res = std::get<identify::IdentifyResult>(r);
      J.push_back(res.plant.J_kg_m2 / model::PlantParams{}.J_kg_m2 - 1.0);
      bound = res.params[0].crlb_relative;
      bound_correlated = res.params[0].crlb_correlated_relative;
      QVERIFY(std::isfinite(bound) && bound > 0);
    }
    double mean = 0, var = 0;
    for (const double e : J) mean += e / static_cast<double>(J.size());
    for (const double e : J) var += (e - mean) * (e - mean) / static_cast<double>(J.size() - 1);
    const double spread = std::sqrt(var);
    qInfo("J: spread of the estimates over 6 seeds %.3g, information bound %.3g (correlated %.3g), relative",
          spread, bound, bound_correlated);
    // Six seeds estimate a standard deviation to about +-30 %: a factor 2.5 either way is a failure.
    QVERIFY2(spread > bound / 2.5 && spread < bound * 2.5, qPrintable(QString::number(spread / bound)));
    // White errors: the residuals' autocorrelation changes the bound little.
    QVERIFY(bound_correlated >= bound && bound_correlated < 1.5 * bound);
  }

  void standstillCannotGiveTheInertia() {
    model::Scenario s = run_scenario(model::PlantParams{}, 0.3);
    s.reference.cos_A_rad = 0.0;  // the drive holds the shaft at rest
    const auto samples = simulate(s);
    const std::vector<identify::RecordedRun> runs{identify::recorded_run_from_samples("rest", s, samples)};
    identify::IdentifyOptions o;
    o.fit = {"plant.R_s_Ohm", "plant.J_kg_m2"};
    auto r = identify::identify_plant(runs, s.plant, o);
    QVERIFY(std::holds_alternative<std::string>(r));
    const std::string& e = std::get<std::string>(r);
    QVERIFY2(e.find("speed never left zero") != std::string::npos, e.c_str());
    QVERIFY2(e.find("plant.J_kg_m2 is not identifiable from this recording") != std::string::npos, e.c_str());
  }

  void keysThatCannotBeFittedAreRefused() {
    const std::vector<identify::RecordedRun> runs{recording(model::PlantParams{}, 0.2)};
    const auto error_of = [&](std::vector<std::string> keys) {
      identify::IdentifyOptions o;
      o.fit = std::move(keys);
      auto r = identify::identify_plant(runs, model::PlantParams{}, o);
      return std::holds_alternative<std::string>(r) ? std::get<std::string>(r) : std::string();
    };
    QVERIFY(error_of({"plant.L_lr_H"}).find("not identifiable from terminal data") != std::string::npos);
    QVERIFY(error_of({"plant.R_r_ext_Ohm"}).find("fit plant.R_r_Ohm") != std::string::npos);
    QVERIFY(error_of({"plant.pole_pairs"}).find("whole number") != std::string::npos);
    QVERIFY(error_of({"plant.nope"}).find("not a plant parameter") != std::string::npos);
    QVERIFY(error_of({"R_s_Ohm", "plant.R_s_Ohm"}).find("twice") != std::string::npos);
    // Without friction in the plant, a friction coefficient leaves no trace in the data.
    model::PlantParams frictionless;
    frictionless.friction_enabled = 0.0;
    model::Scenario told = run_scenario(frictionless, 0.2);
    const std::vector<identify::RecordedRun> smooth{
        identify::recorded_run_from_samples("smooth", told, simulate(told))};
    identify::IdentifyOptions o;
    o.fit = {"plant.J_kg_m2", "plant.F_v_N_m_s_per_rad"};
    auto r = identify::identify_plant(smooth, frictionless, o);
    QVERIFY(std::holds_alternative<std::string>(r));
    QVERIFY2(
        std::get<std::string>(r).find("plant.F_v_N_m_s_per_rad is not identifiable") != std::string::npos,
        std::get<std::string>(r).c_str());
  }

  void recordingsAreCheckedColumnByColumn() {
    const model::Scenario s = model::paper_scenario();
    const auto error_of = [&](const char* text) {
      auto r = identify::parse_recorded_run("rec.csv", text, s);
      return std::holds_alternative<std::string>(r) ? std::get<std::string>(r) : std::string();
    };
    QVERIFY(error_of("t [s],theta [rad]\n0,0\n").find("no column \"i_qse_ref [A]\"") != std::string::npos);
    QVERIFY(error_of("theta [rad],i_qse_ref [A]\n0,0\n").find("no column \"t [s]\"") != std::string::npos);
    QVERIFY(error_of("t [s],i_qse_ref [A],s [rad/s]\n0,0,0\n").find("nothing to fit") != std::string::npos);
    QVERIFY(error_of("t [s],i_qse_ref [A],omega [rad/s]\n0,0,0\n0.0001,0,0\n").find("line 3") !=
            std::string::npos);  // half a position period
    QVERIFY(error_of("t [s],i_qse_ref [A],omega [rad/s]\n0,0,0\n0.0002,x,0\n").find("i_qse_ref") !=
            std::string::npos);
    // A hardware recording (format 2): comment lines, a tick column, decimation 2 -> rows on every
    // second position tick; a last line cut short is ignored.
    auto r = identify::parse_recorded_run(
        "rec.csv",
        "# smc-workbench hardware recording, format 2\ntick,t [s],omega [rad/s],i_qse_ref [A]\n"
        "10,0,0,1\n12,0.0004,0.5,1\n14,0.0008,1,1\n16,0.0012,1.",
        s);
    QVERIFY(std::holds_alternative<identify::RecordedRun>(r));
    const auto& run = std::get<identify::RecordedRun>(r);
    QCOMPARE(run.rows(), std::size_t{3});
    QCOMPARE(run.tick[2], 4L);
    QVERIFY(run.has_gaps);
    QVERIFY(run.has[1] && !run.has[0]);
    QCOMPARE(run.max_abs_omega(), 1.0);
  }
};

QTEST_GUILESS_MAIN(TestIdentify)
#include "test_identify.moc"
