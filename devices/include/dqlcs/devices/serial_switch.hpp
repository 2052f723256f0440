#pragma once
// The logic switching circuit (§5.1.1): the command computer has one serial port, which the
// switch connects either to the radio modem (the host) or to the base computer. A toggle takes
// a fixed time; characters that arrive from the host while the port faces the base are lost.
#include "dqlcs/core/scheduler.hpp"
#include "dqlcs/devices/trace.hpp"

#include <cstdint>

namespace dqlcs::devices {

enum class Port : std::uint8_t { host, base };

/// Told when a toggle has completed.
class SwitchListener {
public:
  virtual void on_switched() = 0;

protected:
  ~SwitchListener() = default;
};

class SerialSwitch final : public EventHandler {
public:
  SerialSwitch(Scheduler& sched, SimTime toggle_time, Tracer trace)
      : sched_(sched), toggle_time_(toggle_time), trace_(trace) {}
  void connect(SwitchListener& listener) { listener_ = &listener; }

  [[nodiscard]] Port position() const { return position_; }
  /// Starts a toggle to `p`, made for the command `why` (steps 5, 7, 9, 11 of §5.1.6).
  void toggle_to(Port p, CommandKind why);

  void on_event(std::uint32_t kind, std::uint64_t arg) override;

private:
  Scheduler& sched_;
  SimTime toggle_time_;
  Tracer trace_;
  SwitchListener* listener_ = nullptr;
  Port position_ = Port::host;
};

} // namespace dqlcs::devices
