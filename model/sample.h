#pragma once
// One plain sample per output tick, the single record type every source produces (simulation,
// link, a recording file) and every sink consumes (recorder, metrics, CSV, plots, link).
// Frames: d-q "e" quantities are in the synchronous (rotor-flux) frame of the controller,
// stationary-frame currents are amplitude-invariant (phase peak). Errors are measured - reference.
#include <cstdint>

namespace smc::model {

enum SampleFlags : std::uint32_t {
  kFlagCurrentLimited = 1u << 0,     ///< i*_qse clipped at the current limit
  kFlagVoltageLimited = 1u << 1,     ///< current-loop voltage at the V_dc/sqrt(3) circle
  kFlagInverterSaturated = 1u << 2,  ///< PWM duties clamped
  kFlagPreRoll = 1u << 3,            ///< before t = 0 (load ramp-in, reference held at zero)
};

struct Sample {
  double t_s;
  double theta_ref_rad, theta_rad, omega_ref_rad_per_s, omega_rad_per_s;  ///< measured theta, omega
  double theta_err_rad, omega_err_rad_per_s;
  double i_qse_ref_A, i_qse_A, i_dse_ref_A, i_dse_A;  ///< commands and measured, synchronous frame
  double s_rad_per_s;                                 ///< sliding variable of the active controller
  double T_e_N_m;                                     ///< air-gap torque of the plant
  double T_fric_N_m, T_visc_N_m, T_wind_N_m, T_coul_N_m, T_strib_N_m;
  double T_load_N_m;
  double v_dse_V, v_qse_V;                      ///< synchronous-frame voltage command
  double i_ds_A, i_qs_A;                        ///< plant stator currents, stationary frame
  double psi_r_Wb;                              ///< plant rotor flux magnitude |Llr i_r + Lm i_m|
  double theta_true_rad, omega_true_rad_per_s;  ///< plant state (differs from measured with sensors)
  std::uint32_t flags;
};

/// Column names with units, in the order of sample_values(); shared by CSV, MAT and the GUI.
struct SampleColumn {
  const char* name;
  const char* unit;
  double Sample::*field;
};
inline constexpr SampleColumn kSampleColumns[] = {
    {"t", "s", &Sample::t_s},
    {"theta_ref", "rad", &Sample::theta_ref_rad},
    {"theta", "rad", &Sample::theta_rad},
    {"omega_ref", "rad/s", &Sample::omega_ref_rad_per_s},
    {"omega", "rad/s", &Sample::omega_rad_per_s},
    {"theta_err", "rad", &Sample::theta_err_rad},
    {"omega_err", "rad/s", &Sample::omega_err_rad_per_s},
    {"i_qse_ref", "A", &Sample::i_qse_ref_A},
    {"i_qse", "A", &Sample::i_qse_A},
    {"i_dse_ref", "A", &Sample::i_dse_ref_A},
    {"i_dse", "A", &Sample::i_dse_A},
    {"s", "rad/s", &Sample::s_rad_per_s},
    {"T_e", "N m", &Sample::T_e_N_m},
    {"T_fric", "N m", &Sample::T_fric_N_m},
    {"T_visc", "N m", &Sample::T_visc_N_m},
    {"T_wind", "N m", &Sample::T_wind_N_m},
    {"T_coul", "N m", &Sample::T_coul_N_m},
    {"T_strib", "N m", &Sample::T_strib_N_m},
    {"T_load", "N m", &Sample::T_load_N_m},
    {"v_dse", "V", &Sample::v_dse_V},
    {"v_qse", "V", &Sample::v_qse_V},
    {"i_ds", "A", &Sample::i_ds_A},
    {"i_qs", "A", &Sample::i_qs_A},
    {"psi_r", "Wb", &Sample::psi_r_Wb},
    {"theta_true", "rad", &Sample::theta_true_rad},
    {"omega_true", "rad/s", &Sample::omega_true_rad_per_s},
};

/// Receives samples as they are produced. finish() is called once at the end of a run.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void on_sample(const Sample& s) = 0;
  virtual void finish() {}
};

}  // namespace smc::model
