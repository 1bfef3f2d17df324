// mps2-an386 start-up: the vector table, the reset handler and the fault handlers. The reset handler
// runs on the stack the hardware loads from vector 0; it enables the FPU before anything else (any FP
// instruction before the CPACR write HardFaults), paints the stack for the high-water mark, sets up
// .data and .bss, runs the C++ static constructors, then main(); main's return value is the exit code.
#include <cstddef>
#include <cstdint>

#include "hardware/firmware/board.h"
#include "hardware/firmware/boards/mps2-an386/board_private.h"
#include "hardware/firmware/cortex_m/registers.h"
#include "hardware/firmware/cortex_m/semihosting.h"

extern "C" {
void __libc_init_array();
// __libc_init_array calls _init; with -nostartfiles there is no crti.o to define it.
void _init() {}
// The firmware never returns from main, so static destructors never run: nothing to register (and
// newlib's atexit list could otherwise want the heap).
int __aeabi_atexit(void*, void (*)(void*), void*) {
  return 0;
}
void* __dso_handle = nullptr;
// A pure virtual call is a bug: report it like a fault (libstdc++'s version would print and abort).
[[noreturn]] void __cxa_pure_virtual() {
  smc::cortex_m::semihost_write("smc-firmware: pure virtual function called\n");
  smc::cortex_m::semihost_exit(smc::board::kExitFault);
}

[[noreturn]] void reset_isr() noexcept;
void hard_fault_isr() noexcept;
[[noreturn]] void default_isr() noexcept;
[[noreturn]] void hard_fault_report(const std::uint32_t* frame) noexcept;
}

namespace {

using Handler = void (*)() noexcept;

// Cortex-M vector table: the initial stack pointer, 15 system exceptions, then the board's interrupts
// (AN386: UART0 RX = IRQ 0, UART0 TX = IRQ 1, ... 32 in all).
struct VectorTable {
  const void* initial_sp;
  Handler system[15];
  Handler irq[32];
};

void paint_stack() noexcept {
  // Everything below the current stack pointer (less a margin for this frame) is unused yet.
  std::uintptr_t sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  volatile std::uint32_t* p = __stack_bottom;
  const auto* end = reinterpret_cast<volatile std::uint32_t*>(sp - 64);
  while (p < end) *p++ = smc::board::detail::kStackPaint;
}

// The fault report: the stacked frame (r0-r3, r12, lr, pc, xPSR) and the fault status registers.
char* append(char* p, const char* text) noexcept {
  while (*text != '\0') *p++ = *text++;
  return p;
}
char* append_hex(char* p, std::uint32_t v) noexcept {
  *p++ = '0';
  *p++ = 'x';
  for (int shift = 28; shift >= 0; shift -= 4) *p++ = "0123456789abcdef"[(v >> shift) & 0xFu];
  return p;
}

}  // namespace

extern "C" constinit const VectorTable vector_table __attribute__((section(".isr_vector"), used)) = {
    __stack_top,
    {
        reset_isr,       // reset
        default_isr,     // NMI
        hard_fault_isr,  // HardFault
        default_isr,     // MemManage (disabled: escalates to HardFault)
        default_isr,     // BusFault (disabled: escalates to HardFault)
        default_isr,     // UsageFault (disabled: escalates to HardFault)
        nullptr, nullptr, nullptr, nullptr,
        default_isr,  // SVCall
        default_isr,  // DebugMonitor
        nullptr,
        default_isr,  // PendSV
        systick_isr,  // SysTick: the control tick
    },
    {
        uart0_rx_isr, uart0_tx_isr, default_isr, default_isr, default_isr, default_isr, default_isr,
        default_isr,  default_isr,  default_isr, default_isr, default_isr, default_isr, default_isr,
        default_isr,  default_isr,  default_isr, default_isr, default_isr, default_isr, default_isr,
        default_isr,  default_isr,  default_isr, default_isr, default_isr, default_isr, default_isr,
        default_isr,  default_isr,  default_isr, default_isr,
    },
};

extern "C" [[noreturn]] void reset_isr() noexcept {
  using namespace smc::cortex_m;
  scb_cpacr() = scb_cpacr() | kCpacrCp10Cp11Full;  // FPU: CP10 and CP11 full access
  dsb_isb();                                       // ...in effect before the next instruction
  paint_stack();
  for (std::uint32_t *src = __data_load, *dst = __data_start; dst < __data_end;) *dst++ = *src++;
  for (std::uint32_t* dst = __bss_start; dst < __bss_end;) *dst++ = 0;
  __libc_init_array();
  // A branch rather than a call expression: ISO C++ forbids calling main from the program.
  int code;
  __asm__ volatile("bl main\n mov %0, r0"
                   : "=r"(code)
                   :
                   : "r0", "r1", "r2", "r3", "r12", "lr", "cc", "memory");
  smc::board::exit(code);
}

// Which stack the fault frame is on (EXC_RETURN bit 2), then the report in C++.
extern "C" __attribute__((naked)) void hard_fault_isr() noexcept {
  __asm__ volatile(
      "tst lr, #4\n"
      "ite eq\n"
      "mrseq r0, msp\n"
      "mrsne r0, psp\n"
      "b hard_fault_report\n");
}

extern "C" [[noreturn]] __attribute__((used)) void hard_fault_report(const std::uint32_t* frame) noexcept {
  using namespace smc::cortex_m;
  char text[192];
  char* p = append(text, "smc-firmware: HardFault: pc ");
  p = append_hex(p, frame[6]);
  p = append(p, " lr ");
  p = append_hex(p, frame[5]);
  p = append(p, " xpsr ");
  p = append_hex(p, frame[7]);
  p = append(p, " cfsr ");
  p = append_hex(p, scb_cfsr());
  p = append(p, " hfsr ");
  p = append_hex(p, scb_hfsr());
  p = append(p, " bfar ");
  p = append_hex(p, scb_bfar());
  p = append(p, "\n");
  *p = '\0';
  semihost_write(text);
  semihost_exit(smc::board::kExitFault);
}

extern "C" [[noreturn]] void default_isr() noexcept {
  std::uint32_t ipsr;
  __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
  char text[64];
  char* p = append(text, "smc-firmware: unexpected exception ");
  p = append_hex(p, ipsr & 0x1FFu);
  p = append(p, "\n");
  *p = '\0';
  smc::cortex_m::semihost_write(text);
  smc::cortex_m::semihost_exit(smc::board::kExitFault);
}
