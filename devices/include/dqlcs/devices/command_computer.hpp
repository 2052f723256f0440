#pragma once
// Curly's command computer (§5.1.1, §5.1.3-§5.1.6): the on-board microcontroller between the
// radio modem, the serial switch, the sensors and the base. Its execution cycle, from its own
// point of view (§5.1.6), and where each step happens:
//
//   step                                                        handler
//   1  establish communication with the host (ready)            on_switched() -> ready; start of a trial: idle
//   2  receive the request for sensor data                      receive(protocol::request)
//   3  E-stop latched: send the E-stop character                receive() -> send protocol::estop
//      otherwise read the sensors, one ping a group,            start_sensing(), poll_group(), on_event(echo)
//      package the bytes,                                       on_event(echo) -> package, on_event(packaged)
//      and send them, a character per acknowledgement (§5.1.3) send_hex(), receive(poll character)
//   4  receive the direction command into the buffer            receive(frame_begin ... frame_end)
//   5  toggle the switch to the base                            receive(frame_end) -> SerialSwitch::toggle_to
//   6  send the buffered command to the base                    on_switched() -> BaseLink::transmit
//   7  toggle back to the host, re-establish communication      on_base_sent() -> toggle_to, on_switched() -> ready
//   8  receive the velocity command into the buffer             as step 4
//   9  toggle to the base                                       as step 5
//   10 send the velocity command to the base                    as step 6
//   11 go to step 1 (steps 4-10 twice when the action both translates and rotates)
//   E-stop (§5.1.4): the interrupt latches, switches to the     estop_interrupt(), on_event(kill)
//      base and sends KI; later frames are answered with ready
//      and discarded
//
// The host's side of the same cycle (request, acknowledgements, compute, frames, hold) is in
// host_computer.hpp.
#include "dqlcs/core/rng.hpp"
#include "dqlcs/core/scheduler.hpp"
#include "dqlcs/core/sensor_packet.hpp"
#include "dqlcs/devices/arena.hpp"
#include "dqlcs/devices/b12_base.hpp"
#include "dqlcs/devices/base_link.hpp"
#include "dqlcs/devices/estop_monitor.hpp"
#include "dqlcs/devices/geometry.hpp"
#include "dqlcs/devices/protocol.hpp"
#include "dqlcs/devices/radio_modem.hpp"
#include "dqlcs/devices/sensors.hpp"
#include "dqlcs/devices/serial_switch.hpp"
#include "dqlcs/devices/trace.hpp"

#include <array>
#include <string>
#include <vector>

namespace dqlcs::devices {

/// What the command computer is wired to: the robot's sensors, the world they see, the lines.
struct CommandComputerPorts {
  const WorldMap& map;
  const std::vector<SensorGroupDef>& groups; ///< in packet order
  std::vector<RngStream>& sonar_rngs;        ///< one per group: misses
  B12Base& base;                             ///< read for the sensors' pose only
  RadioModem& modem;
  SerialSwitch& serial_switch;
  BaseLink& base_link;
  Arena* arena = nullptr; ///< with other robots: the sensors see them too (robot `self` of it)
  std::size_t self = 0;
};

class CommandComputer final : public EventHandler,
                              public CharacterReceiver,
                              public SwitchListener,
                              public BaseListener,
                              public EstopInterrupt {
public:
  CommandComputer(Scheduler& sched, const TimingDef& timing, CommandComputerPorts ports, LinkCounters& counters,
                  Tracer trace);

  void receive(char c, bool parity_ok) override; ///< from the host, if the switch faces it
  void on_switched() override;
  void on_base_sent() override;
  /// The E-stop's high-priority interrupt (§5.1.4).
  void estop_interrupt() override;
  void on_event(std::uint32_t kind, std::uint64_t arg) override;

  /// The hex characters of the last packet packed (for the host's integrity check, never for learning).
  [[nodiscard]] const std::string& packet() const { return hex_; }

private:
  enum Event : std::uint32_t { echo = 0, packaged = 1, kill = 2 };
  enum class State : std::uint8_t { idle, sensing, packaging, serving, framing, to_base, transmitting, to_host };
  [[nodiscard]] bool listening() const {
    return state_ == State::idle || state_ == State::serving || state_ == State::framing;
  }
  void start_sensing();
  void poll_group();
  void send_hex(std::size_t index, bool again);
  void end_frame();

  Scheduler& sched_;
  const TimingDef& timing_;
  CommandComputerPorts ports_;
  LinkCounters& counters_;
  Tracer trace_;
  std::vector<GroupOptics> optics_; ///< one per group, in packet order: its cones' cosines
  State state_ = State::idle;
  bool estop_latched_ = false;
  std::size_t group_ = 0;
  std::array<GroupReading, kMaxSensorGroups> readings_{};
  std::string hex_;
  std::size_t last_sent_ = 0; ///< 1-based index of the last sensor character sent
  std::string buffer_;        ///< the command being received (steps 4, 8)
  bool frame_damaged_ = false;
  CommandKind executing_ = CommandKind::none; ///< the command of the frame being executed
};

} // namespace dqlcs::devices
