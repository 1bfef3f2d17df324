#pragma once
// The few Cortex-M4 core registers the firmware touches (Armv7-M Architecture Reference Manual, B3):
// the System Control Block, SysTick, the NVIC and the FPU's coprocessor access register. Addresses are
// fixed by the architecture, the same on every Cortex-M4 board, so they live here and not in a board.
#include <cstdint>

namespace smc::cortex_m {

template <std::uintptr_t kAddress>
inline volatile std::uint32_t& reg() noexcept {
  return *reinterpret_cast<volatile std::uint32_t*>(kAddress);
}

// System Control Block.
inline volatile std::uint32_t& scb_icsr() noexcept {
  return reg<0xE000ED04>();
}  ///< interrupt control/state
inline volatile std::uint32_t& scb_vtor() noexcept {
  return reg<0xE000ED08>();
}  ///< vector table offset
inline volatile std::uint32_t& scb_shpr3() noexcept {
  return reg<0xE000ED20>();
}  ///< PendSV, SysTick priority
inline volatile std::uint32_t& scb_cfsr() noexcept {
  return reg<0xE000ED28>();
}  ///< configurable fault status
inline volatile std::uint32_t& scb_hfsr() noexcept {
  return reg<0xE000ED2C>();
}  ///< hard fault status
inline volatile std::uint32_t& scb_mmfar() noexcept {
  return reg<0xE000ED34>();
}  ///< memory-management address
inline volatile std::uint32_t& scb_bfar() noexcept {
  return reg<0xE000ED38>();
}  ///< bus fault address
inline volatile std::uint32_t& scb_cpacr() noexcept {
  return reg<0xE000ED88>();
}  ///< coprocessor access
inline constexpr std::uint32_t kIcsrPendStSet = 1u << 26;        ///< SysTick pending
inline constexpr std::uint32_t kCpacrCp10Cp11Full = 0xFu << 20;  ///< FPU: full access

// SysTick (24-bit down-counter).
inline volatile std::uint32_t& systick_csr() noexcept {
  return reg<0xE000E010>();
}  ///< control and status
inline volatile std::uint32_t& systick_rvr() noexcept {
  return reg<0xE000E014>();
}  ///< reload value
inline volatile std::uint32_t& systick_cvr() noexcept {
  return reg<0xE000E018>();
}  ///< current value
inline constexpr std::uint32_t kSysTickEnable = 1u << 0;
inline constexpr std::uint32_t kSysTickInterrupt = 1u << 1;
inline constexpr std::uint32_t kSysTickCoreClock = 1u << 2;  ///< count the processor clock
inline constexpr std::uint32_t kSysTickMaxReload = 0x00FFFFFFu;

// NVIC: enable and priority of external interrupt n.
inline void nvic_enable(unsigned irq) noexcept {
  reinterpret_cast<volatile std::uint32_t*>(0xE000E100)[irq / 32] = 1u << (irq % 32);
}
inline void nvic_set_priority(unsigned irq, std::uint8_t priority) noexcept {
  reinterpret_cast<volatile std::uint8_t*>(0xE000E400)[irq] = priority;
}

// Interrupt masking (PRIMASK). A saved-and-restored mask nests: safe in an interrupt handler too.
inline std::uint32_t irq_save() noexcept {
  std::uint32_t primask;
  __asm__ volatile("mrs %0, primask\n cpsid i" : "=r"(primask) : : "memory");
  return primask;
}
inline void irq_restore(std::uint32_t primask) noexcept {
  __asm__ volatile("msr primask, %0" : : "r"(primask) : "memory");
}
inline void dsb_isb() noexcept {
  __asm__ volatile("dsb\n isb" : : : "memory");
}

}  // namespace smc::cortex_m
