#include "model/closed_loop.h"

#include <cmath>

#include "control/transforms.h"

namespace smc::model {

using control::real_t;

ClosedLoop::ClosedLoop(const Scenario& scenario)
    : sc_(scenario),
      drive_(effective_drive(sc_)),
      gains_(control::derive_current_loop(drive_)),
      pc_(plant_constants<double>(sc_.plant, sc_.load.J_added_kg_m2)),
      encoder_(sc_.sensors),
      Tc_s_(1.0 / static_cast<double>(drive_.f_current_Hz)),
      n_pos_(std::lround(static_cast<double>(drive_.position_divider))),
      n_out_(n_pos_ * std::lround(sc_.sim.output_divider)),
      t_start_s_(start_time_s(sc_)) {
  pc_.params = &sc_.plant;  // the copy owned here
  ideal_current_sensors_ = sc_.sensors.adc_bits == 0.0 && sc_.sensors.current_offset_A == 0.0;
  ticks_total_ = std::lround((sc_.sim.duration_s - t_start_s_) / Tc_s_);
  if (sc_.sim.integration == 0.0 && sc_.inverter.mode == 0.0)
    exp_ = std::make_unique<ExpStepper>(sc_.plant, Tc_s_);
  if (sc_.reference_table) table_view_ = sc_.reference_table->view();
  delay_ticks_ = std::lround(sc_.sim.computation_delay_ticks);
  meas_delay_ = static_cast<std::size_t>(std::lround(sc_.sim.measurement_delay_ticks));
  initialise();
}

void ClosedLoop::initialise() {
  if (sc_.sim.initially_fluxed != 0.0) {
    // At rest with the rotor flux built up along theta_e = 0: i_s = i*_dse, i_r = 0, i_m = i_s is an
    // exact steady state of eq. 1 at zero speed; the d-axis integrator holds its resistive drop.
    x_.i.i_ds_A = static_cast<double>(drive_.i_dse_ref_A);
    settle_magnetising(x_);
    vc_state_.int_d_V = drive_.est_R_s_Ohm * drive_.i_dse_ref_A;
    v_pending_ = {static_cast<double>(vc_state_.int_d_V), 0.0};
  }
  control::reset(pc_state_);
  // The delayed measurements start as the shaft at rest.
  for (auto& e : meas_fifo_) e = EncoderSample{x_.theta_r_rad, x_.omega_r_rad_per_s};
}

void ClosedLoop::advance_plant(const control::DQ<double>& v_cmd, double T_load_N_m) {
  const double V_dc = sc_.inverter.V_dc_V;
  PlantInput<double> u{0.0, 0.0, T_load_N_m};
  if (sc_.inverter.mode == 0.0) {
    const auto avg = average_inverter(v_cmd, V_dc);
    inverter_saturated_ = avg.saturated;
    u.v_ds_V = avg.v_V.d;
    u.v_qs_V = avg.v_V.q;
    if (exp_) {
      exp_->step(x_, pc_, u);
      return;
    }
    const auto f = [&](double, const PlantState<double>& y) { return plant_derivative(pc_, y, u); };
    const long n = std::max(1L, std::lround(std::ceil(Tc_s_ / sc_.sim.rk4_step_s - 1e-9)));
    const double h = Tc_s_ / static_cast<double>(n);
    for (long k = 0; k < n; ++k) x_ = rk4_step(f, 0.0, x_, h);
    return;
  }
  // PWM: constant-voltage segments of one carrier period, each integrated with RK4.
  const auto i_abc = control::inverse_clarke(control::DQ<double>{x_.i.i_ds_A, x_.i.i_qs_A});
  const PwmPeriod period = pwm_period(sc_.inverter, v_cmd, i_abc);
  inverter_saturated_ = period.saturated;
  double t0 = 0.0;
  for (const auto& seg : period.used()) {
    const double dt = seg.t_end_s - t0;
    t0 = seg.t_end_s;
    if (dt <= 0.0) continue;
    u.v_ds_V = seg.v_ds_V;
    u.v_qs_V = seg.v_qs_V;
    const auto f = [&](double, const PlantState<double>& y) { return plant_derivative(pc_, y, u); };
    const long n = std::max(1L, std::lround(std::ceil(dt / sc_.sim.rk4_step_s - 1e-9)));
    const double h = dt / static_cast<double>(n);
    for (long k = 0; k < n; ++k) x_ = rk4_step(f, 0.0, x_, h);
  }
}

void ClosedLoop::tick(SampleSink& sink) {
  const double t = time_s();
  // 1. Position/speed controller at its own rate.
  if (pos_phase_ == 0) {
    const double T_pos = Tc_s_ * static_cast<double>(n_pos_);
    const EncoderSample now = encoder_.sample(x_.theta_r_rad, x_.omega_r_rad_per_s, T_pos);
    // Measurement delay: a short FIFO of encoder samples (a delay of 0 uses the sample at once).
    if (meas_delay_ == 0) {
      enc_ = now;
    } else {
      enc_ = meas_fifo_[meas_pos_];
      meas_fifo_[meas_pos_] = now;
      meas_pos_ = (meas_pos_ + 1) % meas_delay_;
    }
    const auto* table = sc_.reference_table ? &table_view_ : nullptr;
    ref_ = control::reference_at(sc_.reference, table, static_cast<real_t>(t));
    const control::PositionControllerIn in{ref_.theta_rad, ref_.omega_rad_per_s,
                                           static_cast<real_t>(enc_.theta_meas_rad),
                                           static_cast<real_t>(enc_.omega_meas_rad_per_s)};
    pc_out_ = control::position_controller_step(sc_.controller, sc_.gains, pc_state_, in,
                                                static_cast<real_t>(T_pos));
    if (command_scale_ != 1.0) pc_out_.i_qse_ref_A *= static_cast<real_t>(command_scale_);
  }
  // 2. Current sensors and the current loop.
  control::DQ<double> i_meas{x_.i.i_ds_A, x_.i.i_qs_A};
  if (!ideal_current_sensors_) {
    const auto abc = control::inverse_clarke(i_meas);
    i_meas = control::clarke(control::ABC<double>{measure_current_A(sc_.sensors, abc.a),
                                                  measure_current_A(sc_.sensors, abc.b),
                                                  measure_current_A(sc_.sensors, abc.c)});
  }
  const control::VectorControlIn vin{static_cast<real_t>(i_meas.d),
                                     static_cast<real_t>(i_meas.q),
                                     static_cast<real_t>(enc_.omega_meas_rad_per_s),
                                     drive_.i_dse_ref_A,
                                     pc_out_.i_qse_ref_A,
                                     static_cast<real_t>(sc_.inverter.V_dc_V)};
  const auto vout = control::vector_control_step(gains_, drive_, vc_state_, vin, static_cast<real_t>(Tc_s_));
  // 3. Computation delay: with one tick, apply last tick's command and keep this one for the next.
  const control::DQ<double> v_new{static_cast<double>(vout.v_ds_ref_V), static_cast<double>(vout.v_qs_ref_V)};
  const control::DQ<double> v_apply = delay_ticks_ == 0 ? v_new : v_pending_;
  v_pending_ = v_new;
  const double T_load =
      load_torque_N_m(sc_.load, sc_.load_profile ? &*sc_.load_profile : nullptr, t + 0.5 * Tc_s_);

  // 5. The sample describes the instant t (before the plant moves on).
  if (out_phase_ == 0) {
    Sample s{};
    s.t_s = t;
    s.theta_ref_rad = ref_.theta_rad;
    s.omega_ref_rad_per_s = ref_.omega_rad_per_s;
    s.theta_rad = enc_.theta_meas_rad;
    s.omega_rad_per_s = enc_.omega_meas_rad_per_s;
    s.theta_err_rad = s.theta_rad - s.theta_ref_rad;
    s.omega_err_rad_per_s = s.omega_rad_per_s - s.omega_ref_rad_per_s;
    s.i_qse_ref_A = pc_out_.i_qse_ref_A;
    s.i_qse_A = vout.i_qse_A;
    s.i_dse_ref_A = drive_.i_dse_ref_A;
    s.i_dse_A = vout.i_dse_A;
    s.s_rad_per_s = pc_out_.s_rad_per_s;
    s.T_e_N_m = air_gap_torque_N_m(pc_.machine, x_.i);
    const auto fr = friction_terms(sc_.plant, x_.omega_r_rad_per_s);
    s.T_fric_N_m = fr.total_N_m();
    s.T_visc_N_m = fr.viscous_N_m;
    s.T_wind_N_m = fr.windage_N_m;
    s.T_coul_N_m = fr.coulomb_N_m;
    s.T_strib_N_m = fr.stribeck_N_m;
    s.T_load_N_m = load_torque_N_m(sc_.load, sc_.load_profile ? &*sc_.load_profile : nullptr, t);
    s.v_dse_V = vout.v_dse_V;
    s.v_qse_V = vout.v_qse_V;
    s.i_ds_A = x_.i.i_ds_A;
    s.i_qs_A = x_.i.i_qs_A;
    const double psi_d = sc_.plant.L_lr_H * x_.i.i_dr_A + sc_.plant.L_m_H * x_.i.i_dm_A;
    const double psi_q = sc_.plant.L_lr_H * x_.i.i_qr_A + sc_.plant.L_m_H * x_.i.i_qm_A;
    s.psi_r_Wb = std::sqrt(psi_d * psi_d + psi_q * psi_q);
    s.theta_true_rad = x_.theta_r_rad;
    s.omega_true_rad_per_s = x_.omega_r_rad_per_s;
    s.flags = (pc_out_.saturated ? kFlagCurrentLimited : 0u) |
              (vout.voltage_limited ? kFlagVoltageLimited : 0u) |
              (inverter_saturated_ ? kFlagInverterSaturated : 0u) | (t < 0.0 ? kFlagPreRoll : 0u);
    sink.on_sample(s);
  }
  // 4. Plant over one current-loop period.
  advance_plant(v_apply, T_load);
  ++tick_;
  // Phase counters instead of tick_ % n: an integer division per tick is measurable here.
  if (++pos_phase_ == n_pos_) pos_phase_ = 0;
  if (++out_phase_ == n_out_) out_phase_ = 0;
}

bool ClosedLoop::advance(long n, SampleSink& sink) {
  if (done_) return false;
  for (long k = 0; k < n * n_pos_ && tick_ < ticks_total_; ++k) {
    tick(sink);
    // Checked before every position tick (samples are built only there): nothing non-finite reaches
    // a sink, and a divergence is caught within one position period.
    if (pos_phase_ == 0 && !plant_state_plausible(x_))
      if (auto fault = check_plant_state(x_, time_s())) {
        outcome_.end = RunOutcome::End::diverged;
        outcome_.fault = fault;
        done_ = true;
        break;
      }
  }
  outcome_.t_end_s = time_s();
  outcome_.position_ticks = tick_ / n_pos_;
  if (tick_ >= ticks_total_) done_ = true;
  return !done_;
}

RunOutcome ClosedLoop::run(SampleSink& sink, const std::atomic<bool>* stop) {
  while (advance(1, sink)) {
    if (stop && stop->load(std::memory_order_relaxed)) {
      outcome_.end = RunOutcome::End::stopped;
      done_ = true;
      break;
    }
  }
  sink.finish();
  return outcome_;
}

}  // namespace smc::model
