#pragma once
// The group's communications bus (§4.2.1: Gaff's agents "exchange classifiers over a
// communications bus"): one shared medium at a declared bit rate, each classifier a timed frame
// of its serialised size plus a frame overhead, delivered to every other station on the bus.
// Access is declared: fixed-priority arbitration (the lowest-numbered waiting station wins the
// idle medium, as CAN does) or no arbitration at all (stations that start at once collide and
// back off a random number of slots, binary exponential). A frame may be lost, drawn from the
// bus's own stream.
#include "dqlcs/core/rng.hpp"
#include "dqlcs/core/scheduler.hpp"
#include "dqlcs/core/sharing.hpp"
#include "dqlcs/devices/trace.hpp"

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <vector>

namespace dqlcs::devices {

enum class BusAccess : std::uint8_t {
  priority, ///< arbitration: the lowest-numbered waiting station sends, the others wait
  collide,  ///< none: stations that start at once garble each other's frames and back off
};

/// "priority" or "collide", as a scenario writes it.
const char* access_name(BusAccess a);

struct BusDef {
  double bit_rate_bps = 9600.0;           ///< the medium's rate (ours: a 1990s packet radio)
  std::uint32_t frame_overhead_bits = 48; ///< per frame: addresses, length, CRC (ours)
  BusAccess access = BusAccess::priority; ///<
  SimTime slot = SimTime::from_ms(5);     ///< collide: one backoff slot
  std::uint32_t max_attempts = 16;        ///< collide: a frame collided this often is dropped (counted lost)
  double loss_probability = 0.0;          ///< a frame vanishes on the medium (stream "bus"); 0: no draw
  /// The time a frame of `payload_bits` holds the medium: (payload + overhead) / bit rate, whole ns up.
  [[nodiscard]] SimTime frame_time(std::uint32_t payload_bits) const;
};

/// What the bus carried (of one group trial, or summed over a run).
struct BusCounters {
  std::uint64_t frames = 0;     ///< frames sent on the medium, collided ones included
  std::uint64_t bytes = 0;      ///< their bytes, overhead included (bits / 8, rounded up, a frame)
  std::uint64_t collisions = 0; ///< times two or more frames garbled each other
  std::uint64_t lost = 0;      ///< frames that vanished, were dropped after max_attempts or were cut off at trial_limit
  std::uint64_t delivered = 0; ///< frames that reached the other stations
  BusCounters& operator+=(const BusCounters& o);
};

/// A station's receiver: handed every intact frame another station sent.
class BusReceiver {
public:
  virtual void on_frame(std::size_t from, const SharedClassifier& c) = 0;

protected:
  ~BusReceiver() = default;
};

class Bus final : public EventHandler {
public:
  Bus(Scheduler& sched, const BusDef& def, std::size_t stations, RngStream& rng, BusCounters& counters,
      Tracer trace = Tracer());
  /// Station `i` listens with `r` (nullptr: it is not on the bus, and sends nothing).
  void attach(std::size_t i, BusReceiver* r) { receivers_[i] = r; }
  /// Station `i` leaves the bus (its robot broke down): it hears nothing more, and its frames
  /// still waiting are given up (counted lost); one already on the medium finishes.
  void detach(std::size_t i);
  /// Queues a frame from station `from`; it goes when the station wins the idle medium.
  void send(std::size_t from, const SharedClassifier& c);
  /// Nothing on the medium and nothing waiting.
  [[nodiscard]] bool idle() const;
  /// Gives up every frame on the medium or waiting (counted lost): the group trial's time ran out.
  void drop_all();
  /// Called whenever the bus falls idle.
  void on_idle(std::function<void()> f) { on_idle_ = std::move(f); }
  void on_event(std::uint32_t kind, std::uint64_t arg) override;

private:
  enum Event : std::uint32_t { contend = 0, end_of_frame = 1 };
  struct Waiting {
    SharedClassifier frame;
    std::uint32_t attempts = 0;
  };
  void schedule_contention(SimTime at);
  void start();
  void finish();

  Scheduler& sched_;
  const BusDef& def_;
  RngStream& rng_;
  BusCounters& counters_;
  Tracer trace_;
  std::vector<BusReceiver*> receivers_;
  std::vector<std::deque<Waiting>> queues_;
  std::vector<SimTime> ready_at_;   ///< collide: a station backing off waits until then
  std::vector<std::size_t> on_air_; ///< the stations whose frames hold the medium now
  SimTime started_{};               ///< when they began
  bool busy_ = false;
  std::function<void()> on_idle_;
};

} // namespace dqlcs::devices
