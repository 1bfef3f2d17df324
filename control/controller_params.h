#pragma once
// The controller registry: every position controller is defined here, once, and everything else
// (the step dispatch in position_controller.cpp, the sliding variable, the GUI's gain rows, the
// CLI's --controller choices, scenario files and their JSON schema, the protocol's parameter table
// and schema hash, the DC-load note) reads it. Adding a controller: its law's header, one
// SMC_CONTROLLERS line and its gain rows in SMC_CONTROLLER_GAINS (README, "Extending SMC Workbench").
//
// Inputs: none (tables). Outputs: ControllerKind, its names, the per-controller facts of
// ControllerInfo, ControllerGains with the paper's defaults (Tables 1-2, spec sections 5 and 7) and
// its FieldSpec table, and which gains each controller uses. Target code: constexpr tables, no heap.
#include <cstddef>
#include <limits>
#include <span>

#include "control/param_spec.h"
#include "control/scalar.h"

namespace smc::control {

// X(id, name, beta, bound, paper, law)
//   id     the ControllerKind enumerator. The order is the wire's (SELECT_CONTROLLER sends the
//          index) and the schema hash's: append new controllers at the end.
//   name   on the command line, in files, in the protocol's schema hash
//   beta   the gain that is beta of its sliding variable s = omega_err + beta*theta_err (eq. 9)
//   bound  the gain that bounds |i*_qse| below i_q_limit_A (i_q_limit_A itself when none does)
//   paper  true for the paper's four (smc-workbench --run-all, smc-link pil --paper)
//   law    i*_qse [A] before the limit: an expression over g (ControllerGains), st
//          (PositionControllerState), in (PositionControllerIn), s [rad/s] and dt_s [s], expanded in
//          position_controller.cpp, which includes the laws' headers
// PPI has no surface of its own; it reports s with beta = KPP because with speed feed-forward its
// speed-loop error is exactly -s: omega* - omega = KPP*(theta_ref - theta) + omega_ref - omega =
// -(omega_err + KPP*theta_err). So PPI and the sliding-mode laws compare on the same plot of s.
#define SMC_CONTROLLERS(X)                                                                                  \
  X(hosm, "hosm", hosm_beta_per_s, hosm_u_max_A, true,                                                      \
    g.hosm_u_max_A* super_twisting_step(                                                                    \
        SuperTwistingGains{g.hosm_W, g.hosm_lambda, g.hosm_rho, g.hosm_s0_rad_per_s,                        \
                           hosm_form(g) == HosmForm::eq12},                                                 \
        st.hosm_u1, s, dt_s))                                                                               \
  X(sgn, "sgn", sgn_beta_per_s, sgn_k_A, true, signum_law(s, g.sgn_k_A))                                    \
  X(slotine, "slotine", slot_beta_per_s, slot_k_A, true, slotine_law(s, g.slot_k_A, g.slot_phi_rad_per_s))  \
  X(ppi, "ppi", ppi_KPP_per_s, i_q_limit_A, true,                                                           \
    ppi_step(                                                                                               \
        PpiGains{g.ppi_KPP_per_s, g.ppi_KPS_A_s_per_rad, g.ppi_KIS_A_per_rad, g.ppi_speed_ff != real_t(0)}, \
        st.ppi_integral_rad, in.theta_ref_rad, in.omega_ref_rad_per_s, in.theta_rad, in.omega_rad_per_s,    \
        g.i_q_limit_A, dt_s))                                                                               \
  X(sigmoid, "sigmoid", sigmoid_beta_per_s, sigmoid_k_A, false,                                             \
    sigmoid_law(s, g.sigmoid_k_A, g.sigmoid_delta_rad_per_s))                                               \
  X(lpf_sgn, "lpf-sgn", lpf_beta_per_s, lpf_k_A, false,                                                     \
    lpf_switching_step(st.lpf_y_A, s, g.lpf_k_A, g.lpf_cutoff_Hz, dt_s))                                    \
  X(reaching_law, "reaching-law", rl_beta_per_s, i_q_limit_A, false,                                        \
    reaching_law(s, g.rl_KL_A_s_per_rad, g.rl_U_A))                                                         \
  X(tanh_sgn, "tanh", tanh_beta_per_s, tanh_k_A, false, tanh_law(s, g.tanh_k_A, g.tanh_phi_rad_per_s))

#define SMC_CONTROLLER_ENUMERATOR(id, name, beta, bound, paper, law) id,
enum class ControllerKind : unsigned char { SMC_CONTROLLERS(SMC_CONTROLLER_ENUMERATOR) };
#undef SMC_CONTROLLER_ENUMERATOR

#define SMC_CONTROLLER_ONE(id, name, beta, bound, paper, law) +1
inline constexpr std::size_t kControllerCount = 0 SMC_CONTROLLERS(SMC_CONTROLLER_ONE);
#undef SMC_CONTROLLER_ONE

/// Every kind, in enum order (for loops over all controllers).
#define SMC_CONTROLLER_KIND(id, name, beta, bound, paper, law) ControllerKind::id,
inline constexpr ControllerKind kAllControllerKinds[kControllerCount] = {
    SMC_CONTROLLERS(SMC_CONTROLLER_KIND)};
#undef SMC_CONTROLLER_KIND

/// "hosm", "sgn", ...; "?" for a bad value.
const char* controller_name(ControllerKind kind) noexcept;

/// The inverse of controller_name (exact match); leaves `kind` unchanged and returns false otherwise.
bool parse_controller(const char* name, ControllerKind& kind) noexcept;

/// Who uses a gain row: one controller, or every controller (the shared current limit).
namespace gain_owner {
#define SMC_CONTROLLER_OWNER(id, name, beta, bound, paper, law) \
  inline constexpr int id = static_cast<int>(ControllerKind::id);
SMC_CONTROLLERS(SMC_CONTROLLER_OWNER)
#undef SMC_CONTROLLER_OWNER
inline constexpr int all = -1;
}  // namespace gain_owner

/// HOSM's form (row hosm_form): eq. 7 with its |u| > 1 clause (judgement 5), or eq. 12.
enum class HosmForm : unsigned char { eq7 = 0, eq12 = 1 };
inline constexpr const char* kHosmFormNameList[] = {"eq7", "eq12"};
inline constexpr ParamNames kHosmFormNames{kHosmFormNameList, 2};

// X(owner, field, symbol, unit, default, min, max, min_inclusive, max_inclusive, integer, help)
// owner: the gain_owner of the controller that uses the row. Append new rows at the end: the row
// index is the protocol's parameter id. Every range excludes zero where a zero gain would remove the law's
// action or divide by zero.
#define SMC_CONTROLLER_GAINS(X)                                                                           \
  X(gain_owner::hosm, hosm_beta_per_s, "beta_hosm", "1/s", 1.0, 0.0, 1e3, false, true, false,             \
    "HOSM surface slope, s = omega_err + beta*theta_err (eq. 9)")                                         \
  X(gain_owner::hosm, hosm_rho, "rho", "-", 0.5, 0.0, 1.0, false, true, false,                            \
    "Super-twisting exponent of |s|^rho (eq. 7); eq. 8 asks 0 < rho <= 0.5")                              \
  X(gain_owner::hosm, hosm_W, "W", "1/s", 8.0, 0.0, 1e4, false, true, false,                              \
    "Super-twisting integral gain, du1/dt = -W*sgn(s) in normalised u (eqs. 7, 12)")                      \
  X(gain_owner::hosm, hosm_lambda, "lambda", "1/(rad/s)^rho", 0.1, 0.0, 1e3, false, true, false,          \
    "Super-twisting proportional gain, u2 = -lambda*|s|^rho*sgn(s) in normalised u (eqs. 7, 12)")         \
  X(gain_owner::hosm, hosm_u_max_A, "u_max", "A", 9.0, 0.0, 100.0, false, true, false,                    \
    "Scale of the normalised HOSM output, i*_qse = u_max*u (judgement 4)")                                \
  X(gain_owner::hosm, hosm_s0_rad_per_s, "s0", "rad/s", std::numeric_limits<double>::infinity(), 0.0,     \
    std::numeric_limits<double>::infinity(), false, true, false,                                          \
    "Eq. 7: for |s| > s0 the u2 term is held at -lambda*s0^rho*sgn(s); inf: never (judgement 5)")         \
  X(gain_owner::hosm, hosm_form, "HOSM form", "-", 0.0, 0.0, 1.0, true, true, kHosmFormNames,             \
    "0: eq. 7 with the |u| > 1 clause du1/dt = -u (judgement 5); 1: eq. 12, du1/dt = -W*sgn(s) always")   \
  X(gain_owner::sgn, sgn_beta_per_s, "beta_sgn", "1/s", 5.0, 0.0, 1e3, false, true, false,                \
    "Signum-law surface slope (eqs. 9, 13)")                                                              \
  X(gain_owner::sgn, sgn_k_A, "k_sgn", "A", 9.0, 0.0, 100.0, false, true, false,                          \
    "Signum-law gain, i*_qse = -k_sgn*sgn(s) (eq. 13, judgement 6)")                                      \
  X(gain_owner::slotine, slot_beta_per_s, "beta_slot", "1/s", 10.0, 0.0, 1e3, false, true, false,         \
    "Slotine-law surface slope (eqs. 9, 14)")                                                             \
  X(gain_owner::slotine, slot_k_A, "k_slot", "A", 9.0, 0.0, 100.0, false, true, false,                    \
    "Slotine-law gain, i*_qse = -k_slot*sat(s/phi) (eq. 14, judgement 6)")                                \
  X(gain_owner::slotine, slot_phi_rad_per_s, "phi", "rad/s", 0.8, 0.0, 100.0, false, true, false,         \
    "Slotine boundary-layer width (eq. 14)")                                                              \
  X(gain_owner::ppi, ppi_KPP_per_s, "KPP", "1/s", 100.0, 0.0, 1e4, false, true, false,                    \
    "PPI position gain, omega* = KPP*(theta_ref - theta) (section 5)")                                    \
  X(gain_owner::ppi, ppi_KPS_A_s_per_rad, "KPS", "A s/rad", 6.0, 0.0, 1e3, false, true, false,            \
    "PPI speed-loop proportional gain on omega* - omega (section 5)")                                     \
  X(gain_owner::ppi, ppi_KIS_A_per_rad, "KIS", "A/rad", 50.0, 0.0, 1e5, true, true, false,                \
    "PPI speed-loop integral gain on the integral of omega* - omega (section 5); 0: P only")              \
  X(gain_owner::ppi, ppi_speed_ff, "PPI ff", "-", 0.0, 0.0, 1.0, true, true, true,                        \
    "1: add omega_ref to omega*; 0: none, as in the paper (judgement 7)")                                 \
  X(gain_owner::sigmoid, sigmoid_beta_per_s, "beta_sig", "1/s", 5.0, 0.0, 1e3, false, true, false,        \
    "Sigmoid-law surface slope (eq. 9)")                                                                  \
  X(gain_owner::sigmoid, sigmoid_k_A, "k_sig", "A", 9.0, 0.0, 100.0, false, true, false,                  \
    "Sigmoid-law gain, i*_qse = -k*s/(|s| + delta) (section 5, introduction)")                            \
  X(gain_owner::sigmoid, sigmoid_delta_rad_per_s, "delta", "rad/s", 0.05, 0.0, 100.0, false, true, false, \
    "Sigmoid width: the law is within 1 % of sgn for |s| > 99*delta")                                     \
  X(gain_owner::lpf_sgn, lpf_beta_per_s, "beta_lpf", "1/s", 5.0, 0.0, 1e3, false, true, false,            \
    "Low-pass-filtered switching: surface slope (eq. 9)")                                                 \
  X(gain_owner::lpf_sgn, lpf_k_A, "k_lpf", "A", 9.0, 0.0, 100.0, false, true, false,                      \
    "Low-pass-filtered switching: gain of the filtered -k*sgn(s) (eq. 13 through a first-order filter)")  \
  X(gain_owner::lpf_sgn, lpf_cutoff_Hz, "f_c", "Hz", 50.0, 0.0, 1e5, false, true, false,                  \
    "Low-pass-filtered switching: filter cut-off, y += a*(x - y), a = 1 - exp(-2*pi*f_c*dt)")             \
  X(gain_owner::reaching_law, rl_beta_per_s, "beta_rl", "1/s", 5.0, 0.0, 1e3, false, true, false,         \
    "Reaching-law surface slope (eq. 9)")                                                                 \
  X(gain_owner::reaching_law, rl_KL_A_s_per_rad, "K_L", "A s/rad", 5.0, 0.0, 1e3, true, true, false,      \
    "Reaching law i*_qse = -(K_L*s + U*sgn(s)): linear gain (section 5, introduction)")                   \
  X(gain_owner::reaching_law, rl_U_A, "U", "A", 1.0, 0.0, 100.0, false, true, false,                      \
    "Reaching law: switching gain U; U > 0 gives finite-time reaching (section 5, introduction)")         \
  X(gain_owner::all, i_q_limit_A, "i_q_limit", "A", 15.0, 0.0, 100.0, false, true, false,                 \
    "Limit on every controller's i*_qse, +-i_q_limit (section 6)")                                        \
  X(gain_owner::tanh_sgn, tanh_beta_per_s, "beta_tanh", "1/s", 5.0, 0.0, 1e3, false, true, false,         \
    "Tanh-law surface slope (eq. 9)")                                                                     \
  X(gain_owner::tanh_sgn, tanh_k_A, "k_tanh", "A", 9.0, 0.0, 100.0, false, true, false,                   \
    "Tanh-law gain, i*_qse = -k*tanh(s/phi): a smooth sgn (eq. 13 without its discontinuity)")            \
  X(gain_owner::tanh_sgn, tanh_phi_rad_per_s, "phi_tanh", "rad/s", 0.1, 0.0, 100.0, false, true, false,   \
    "Tanh width: the slope at s = 0 is k/phi; within 1 % of sgn for |s| > 2.65*phi")

#define SMC_DECLARE_GAIN_FIELD(owner, name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  real_t name = real_t(def);
struct ControllerGains {
  SMC_CONTROLLER_GAINS(SMC_DECLARE_GAIN_FIELD)
};
#undef SMC_DECLARE_GAIN_FIELD

/// The gain table, in declaration order.
std::span<const FieldSpec<ControllerGains, real_t>> controller_gain_table() noexcept;

/// What the rest of the program looks up per controller (the SMC_CONTROLLERS columns).
struct ControllerInfo {
  ControllerKind kind;
  const char* name;
  real_t ControllerGains::*beta;   ///< the beta of its s (eq. 9)
  real_t ControllerGains::*bound;  ///< the gain bounding |i*_qse| (i_q_limit_A: none below the limit)
  bool paper;                      ///< one of the paper's four controllers
};

#define SMC_CONTROLLER_INFO(id, name, beta, bound, paper, law) \
  {ControllerKind::id, name, &ControllerGains::beta, &ControllerGains::bound, paper},
inline constexpr ControllerInfo kControllers[kControllerCount] = {SMC_CONTROLLERS(SMC_CONTROLLER_INFO)};
#undef SMC_CONTROLLER_INFO

/// The registry entry of `kind` (hosm's for a value out of range).
constexpr const ControllerInfo& controller_info(ControllerKind kind) noexcept {
  const auto i = static_cast<std::size_t>(kind);
  return kControllers[i < kControllerCount ? i : 0];
}

/// Whether gain row `row` of controller_gain_table() is used by `kind` (its own rows and the shared
/// limit). An index past the table: false.
bool controller_uses_gain(ControllerKind kind, std::size_t row) noexcept;

/// The same by key ("hosm_W"); false for an unknown key.
bool controller_uses_gain(ControllerKind kind, const char* key) noexcept;

/// hosm_form as the enum (eq7 for any value but 1).
constexpr HosmForm hosm_form(const ControllerGains& g) noexcept {
  // param_enum(g.hosm_form, HosmForm::eq7) of a two-value enum, in one comparison (the law reads it
  // on every position tick).
  return g.hosm_form == real_t(1) ? HosmForm::eq12 : HosmForm::eq7;
}

}  // namespace smc::control
