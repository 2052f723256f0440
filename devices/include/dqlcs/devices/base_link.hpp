#pragma once
// The wired serial line from the command computer to the B12's base computer (§5.1.5), and the
// base computer at its end: a command arrives when its last character (the terminator) has been
// sent, and the base then runs at the commanded velocities until told otherwise. The base track
// of the trace gets one "moving" span per stretch of constant non-zero velocities.
#include "dqlcs/core/scheduler.hpp"
#include "dqlcs/devices/b12_base.hpp"
#include "dqlcs/devices/protocol.hpp"
#include "dqlcs/devices/trace.hpp"

#include <string>
#include <string_view>

namespace dqlcs::devices {

/// Told when a command has reached the base (steps 6 and 10 of §5.1.6 are over).
class BaseListener {
public:
  virtual void on_base_sent() = 0;

protected:
  ~BaseListener() = default;
};

/// Told whenever the base's velocities change (the E-stop re-solves its time of contact).
class MotionListener {
public:
  virtual void on_motion_changed() = 0;

protected:
  ~MotionListener() = default;
};

class BaseLink final : public EventHandler {
public:
  BaseLink(Scheduler& sched, const SerialDef& line, B12Base& base, LinkCounters& counters, Tracer trace)
      : sched_(sched), char_time_(line.char_time()), base_(base), counters_(counters), trace_(trace) {}
  void connect(BaseListener& listener, MotionListener& motion) {
    listener_ = &listener;
    motion_ = &motion;
  }

  /// Sends `command` and its terminator; the base executes it on arrival.
  void transmit(std::string_view command);
  /// The E-stop's KI, whose transmission the interrupt has already timed, reaches the base now.
  void kill_now();
  /// The robot breaks down now: the base stops dead and takes no command after (its motion so
  /// far goes to the trace); no command is sent.
  void power_off();
  /// Ends the open "moving" span at now() (at the end of a trial).
  void close_motion();
  /// How long `chars` characters take on this line.
  [[nodiscard]] SimTime time_of(std::size_t chars) const { return char_time_ * static_cast<std::int64_t>(chars); }

  void on_event(std::uint32_t kind, std::uint64_t arg) override;

private:
  void execute(std::string_view command);

  Scheduler& sched_;
  SimTime char_time_; ///< the line's character time, worked out once (#32)
  B12Base& base_;
  LinkCounters& counters_;
  Tracer trace_;
  BaseListener* listener_ = nullptr;
  MotionListener* motion_ = nullptr;
  std::string pending_;    ///< the command on the line
  double segment_v_ = 0.0; ///< the base's velocities since moving_since_ (m/s, rad/s CCW)
  double segment_w_ = 0.0;
  SimTime moving_since_{};
};

} // namespace dqlcs::devices
