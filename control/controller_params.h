#pragma once
// The position controllers' gains (paper Tables 1-2, spec sections 5 and 7), defined once in
// SMC_CONTROLLER_GAINS below. The X-macro generates both the struct (with defaults) and the table
// that validation, the CLI, session files, the GUI editor and the link protocol read.
//
// Inputs: none (a table). Outputs: ControllerGains with the paper's defaults, its FieldSpec table,
// and the controller-kind names used on the command line and in files.
#include <cstddef>
#include <limits>
#include <span>

#include "control/param_spec.h"
#include "control/scalar.h"

namespace smc::control {

enum class ControllerKind : unsigned char { hosm, sgn, slotine, ppi, sigmoid, lpf_sgn, reaching_law };

inline constexpr std::size_t kControllerCount = 7;
static_assert(static_cast<std::size_t>(ControllerKind::reaching_law) + 1 == kControllerCount);

/// Every kind, in enum order (for loops over all controllers).
inline constexpr ControllerKind kAllControllerKinds[kControllerCount] = {
    ControllerKind::hosm,    ControllerKind::sgn,     ControllerKind::slotine,     ControllerKind::ppi,
    ControllerKind::sigmoid, ControllerKind::lpf_sgn, ControllerKind::reaching_law};

/// "hosm", "sgn", "slotine", "ppi", "sigmoid", "lpf-sgn", "reaching-law"; "?" for a bad value.
const char* controller_name(ControllerKind kind) noexcept;

/// The inverse of controller_name (exact match); leaves `kind` unchanged and returns false otherwise.
bool parse_controller(const char* name, ControllerKind& kind) noexcept;

// X(field, symbol, unit, default, min, max, min_inclusive, max_inclusive, integer, help)
// Every range excludes zero where a zero gain would remove the law's action or divide by zero.
#define SMC_CONTROLLER_GAINS(X)                                                                          \
  X(hosm_beta_per_s, "beta_hosm", "1/s", 1.0, 0.0, 1e3, false, true, false,                              \
    "HOSM surface slope, s = omega_err + beta*theta_err (eq. 9)")                                        \
  X(hosm_rho, "rho", "-", 0.5, 0.0, 1.0, false, true, false,                                             \
    "Super-twisting exponent of |s|^rho (eq. 7); eq. 8 asks 0 < rho <= 0.5")                             \
  X(hosm_W, "W", "1/s", 8.0, 0.0, 1e4, false, true, false,                                               \
    "Super-twisting integral gain, du1/dt = -W*sgn(s) in normalised u (eqs. 7, 12)")                     \
  X(hosm_lambda, "lambda", "1/(rad/s)^rho", 0.1, 0.0, 1e3, false, true, false,                           \
    "Super-twisting proportional gain, u2 = -lambda*|s|^rho*sgn(s) in normalised u (eqs. 7, 12)")        \
  X(hosm_u_max_A, "u_max", "A", 9.0, 0.0, 100.0, false, true, false,                                     \
    "Scale of the normalised HOSM output, i*_qse = u_max*u (judgement 4)")                               \
  X(hosm_s0_rad_per_s, "s0", "rad/s", std::numeric_limits<double>::infinity(), 0.0,                      \
    std::numeric_limits<double>::infinity(), false, true, false,                                         \
    "Eq. 7: for |s| > s0 the u2 term is held at -lambda*s0^rho*sgn(s); inf: never (judgement 5)")        \
  X(hosm_form, "HOSM form", "-", 0.0, 0.0, 1.0, true, true, true,                                        \
    "0: eq. 7 with the |u| > 1 clause du1/dt = -u (judgement 5); 1: eq. 12, du1/dt = -W*sgn(s) always")  \
  X(sgn_beta_per_s, "beta_sgn", "1/s", 5.0, 0.0, 1e3, false, true, false,                                \
    "Signum-law surface slope (eqs. 9, 13)")                                                             \
  X(sgn_k_A, "k_sgn", "A", 9.0, 0.0, 100.0, false, true, false,                                          \
    "Signum-law gain, i*_qse = -k_sgn*sgn(s) (eq. 13, judgement 6)")                                     \
  X(slot_beta_per_s, "beta_slot", "1/s", 10.0, 0.0, 1e3, false, true, false,                             \
    "Slotine-law surface slope (eqs. 9, 14)")                                                            \
  X(slot_k_A, "k_slot", "A", 9.0, 0.0, 100.0, false, true, false,                                        \
    "Slotine-law gain, i*_qse = -k_slot*sat(s/phi) (eq. 14, judgement 6)")                               \
  X(slot_phi_rad_per_s, "phi", "rad/s", 0.8, 0.0, 100.0, false, true, false,                             \
    "Slotine boundary-layer width (eq. 14)")                                                             \
  X(ppi_KPP_per_s, "KPP", "1/s", 100.0, 0.0, 1e4, false, true, false,                                    \
    "PPI position gain, omega* = KPP*(theta_ref - theta) (section 5)")                                   \
  X(ppi_KPS_A_s_per_rad, "KPS", "A s/rad", 6.0, 0.0, 1e3, false, true, false,                            \
    "PPI speed-loop proportional gain on omega* - omega (section 5)")                                    \
  X(ppi_KIS_A_per_rad, "KIS", "A/rad", 50.0, 0.0, 1e5, true, true, false,                                \
    "PPI speed-loop integral gain on the integral of omega* - omega (section 5); 0: P only")             \
  X(ppi_speed_ff, "PPI ff", "-", 0.0, 0.0, 1.0, true, true, true,                                        \
    "1: add omega_ref to omega*; 0: none, as in the paper (judgement 7)")                                \
  X(sigmoid_beta_per_s, "beta_sig", "1/s", 5.0, 0.0, 1e3, false, true, false,                            \
    "Sigmoid-law surface slope (eq. 9)")                                                                 \
  X(sigmoid_k_A, "k_sig", "A", 9.0, 0.0, 100.0, false, true, false,                                      \
    "Sigmoid-law gain, i*_qse = -k*s/(|s| + delta) (section 5, introduction)")                           \
  X(sigmoid_delta_rad_per_s, "delta", "rad/s", 0.05, 0.0, 100.0, false, true, false,                     \
    "Sigmoid width: the law is within 1 % of sgn for |s| > 99*delta")                                    \
  X(lpf_beta_per_s, "beta_lpf", "1/s", 5.0, 0.0, 1e3, false, true, false,                                \
    "Low-pass-filtered switching: surface slope (eq. 9)")                                                \
  X(lpf_k_A, "k_lpf", "A", 9.0, 0.0, 100.0, false, true, false,                                          \
    "Low-pass-filtered switching: gain of the filtered -k*sgn(s) (eq. 13 through a first-order filter)") \
  X(lpf_cutoff_Hz, "f_c", "Hz", 50.0, 0.0, 1e5, false, true, false,                                      \
    "Low-pass-filtered switching: filter cut-off, y += a*(x - y), a = 1 - exp(-2*pi*f_c*dt)")            \
  X(rl_beta_per_s, "beta_rl", "1/s", 5.0, 0.0, 1e3, false, true, false,                                  \
    "Reaching-law surface slope (eq. 9)")                                                                \
  X(rl_KL_A_s_per_rad, "K_L", "A s/rad", 5.0, 0.0, 1e3, true, true, false,                               \
    "Reaching law i*_qse = -(K_L*s + U*sgn(s)): linear gain (section 5, introduction)")                  \
  X(rl_U_A, "U", "A", 1.0, 0.0, 100.0, false, true, false,                                               \
    "Reaching law: switching gain U; U > 0 gives finite-time reaching (section 5, introduction)")        \
  X(i_q_limit_A, "i_q_limit", "A", 15.0, 0.0, 100.0, false, true, false,                                 \
    "Limit on every controller's i*_qse, +-i_q_limit (section 6)")

#define SMC_DECLARE_GAIN_FIELD(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  real_t name = real_t(def);
struct ControllerGains {
  SMC_CONTROLLER_GAINS(SMC_DECLARE_GAIN_FIELD)
};
#undef SMC_DECLARE_GAIN_FIELD

/// The gain table, in declaration order.
std::span<const FieldSpec<ControllerGains, real_t>> controller_gain_table() noexcept;

}  // namespace smc::control
