// The dispatch's compile-time check (hardware/protocol/idl.h), as the target session uses it: a
// receiver must have a handler for every message it receives. Compiled by two ctests: with
// SMC_PROBE_COMPLETE every H->T message has one and it compiles; without, GET_STATS has none and it
// must not compile (the first proves the second fails for that reason, not for a wrong command line).
#include "hardware/protocol/idl.h"

using namespace smc::protocol;

struct Receiver {
  void on(const Hello&) {}
  void on(const Heartbeat&) {}
  void on(const AuthResponse&) {}
  void on(const ParamRead&) {}
  void on(const ParamWrite&) {}
  void on(const SelectController&) {}
  void on(const SetReference&) {}
  void on(const StartRun&) {}
  void on(const Stop&) {}
  void on(const PilSensors&) {}
  void on(const ClearFault&) {}
  void on(const CaptureArm&) {}
  void on(const CaptureCommand&) {}
#ifdef SMC_PROBE_COMPLETE
  void on(const GetStats&) {}
#endif
};

void dispatch(const Frame& frame, Receiver& r) {
  visit_message(frame.type, [&](auto tag) {
    using M = typename decltype(tag)::type;
    if constexpr (kTargetReceives<M>) {
      M m;
      if (decode_message(frame, m) == DecodeStatus::ok) r.on(m);
    }
  });
}
