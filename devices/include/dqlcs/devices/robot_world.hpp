#pragma once
// The timed robot world: Curly in its arena, the radio-modem link, the serial switch, the command
// computer's execution cycle (§5.1.6) and the host computer that runs the learner — every
// transmission, toggle, ping and hold a timed event. The host hands the learner decoded sensor
// bytes only.
#include "dqlcs/core/experiment.hpp"
#include "dqlcs/core/rng.hpp"
#include "dqlcs/core/scheduler.hpp"
#include "dqlcs/core/trace.hpp"
#include "dqlcs/devices/b12_base.hpp"
#include "dqlcs/devices/geometry.hpp"
#include "dqlcs/devices/sensors.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace dqlcs::devices {

/// One asynchronous serial character: bits_per_char / baud seconds, plus a fixed latency.
struct SerialDef {
  std::uint32_t baud = 9600;        ///< bits per second
  std::uint32_t bits_per_char = 10; ///< start + 8 data + stop
  SimTime latency{};                ///< added to every character (radio turnaround, buffering)
  [[nodiscard]] SimTime char_time() const {
    return SimTime::from_seconds(static_cast<double>(bits_per_char) / static_cast<double>(baud)) + latency;
  }
};

/// Faults of the radio link (ours: the thesis found the link the weak part of the robot). With
/// either probability above 0 the host runs stop-and-wait recovery: each sensor character is
/// polled by index, each command frame is validated by the command computer and answered, and a
/// missing or corrupted answer is asked for again after a timeout.
struct LinkFaultDef {
  double loss_probability = 0.0;       ///< a modem character vanishes (either direction), own RNG stream
  double corruption_probability = 0.0; ///< one bit of a character flips; even parity (7E1) detects it
  SimTime ack_timeout = SimTime::from_ms(20); ///< wait beyond an answer's nominal time before asking again
  std::uint32_t max_retransmissions = 5;      ///< per character or command; then the cycle is abandoned
  std::uint32_t link_failure_after = 3;       ///< consecutive abandoned cycles that end the trial
  [[nodiscard]] bool enabled() const { return loss_probability > 0.0 || corruption_probability > 0.0; }
};

struct TimingDef {
  SerialDef modem{2400, 10, SimTime::from_ms(5)}; ///< host <-> command computer radio modems (§5.1.3; ours)
  SerialDef base_link{9600, 10, SimTime{}};        ///< command computer -> base computer serial line
  SimTime toggle_time = SimTime::from_ms(1);       ///< logic switching circuit toggle (§5.1.1; ours)
  SimTime package_time = SimTime::from_ms(1);      ///< packing the sensor bytes (ours)
  SimTime host_compute = SimTime::from_ms(20);     ///< host decode + one learner cycle (ours)
  SimTime hold = SimTime::from_ms(1000);           ///< action duration before the next request (§5.3.5; ours)
  double stall_factor = 1.0;                       ///< hold × max(1, stall_factor × stall counter) (§5.3.5)
  LinkFaultDef faults;                             ///< radio link faults and recovery (ours)
};

struct EstopDef {
  double clearance_m = 0.05;            ///< fires when the footprint comes this close to an object
  SimTime poll = SimTime::from_ms(20);  ///< how often the operator/monitor checks (ours)
};

struct RobotDef {
  double radius_m = 0.23;                 ///< footprint radius (B12: ~18 in diameter)
  B12Def base;
  std::vector<SensorGroupDef> groups;     ///< in packet order (left, middle, right on Curly)
  EstopDef estop;
};

struct StartPose {
  std::string name;
  Pose pose;
  double jitter_m = 0.0;    ///< uniform ± jitter of x and y, from the "start" RNG stream
  double jitter_rad = 0.0;  ///< uniform ± jitter of the heading
};

struct WorldModel {
  WorldMap map;
  RobotDef robot;
  TimingDef timing;
  std::vector<StartPose> starts;
  std::uint64_t seed = 1;
  SimTime trial_time_limit = SimTime::from_s(7200); ///< a protocol stuck this long is a bug
};

/// Link and device counters of one trial (or, summed, of a run).
struct LinkCounters {
  std::uint64_t modem_chars_up = 0;       ///< command computer -> host, retransmissions included
  std::uint64_t modem_chars_down = 0;     ///< host -> command computer, retransmissions included
  std::uint64_t chars_delivered = 0;      ///< arrived at the other end (intact or not)
  std::uint64_t chars_lost = 0;           ///< vanished on the modem (sent = delivered + lost)
  std::uint64_t chars_corrupted = 0;      ///< arrived with a parity error (and were discarded)
  std::uint64_t chars_retransmitted = 0;  ///< characters sent again by the recovery protocol
  std::uint64_t cycles_abandoned = 0;     ///< execution cycles given up after max_retransmissions
  std::uint64_t packets_mismatched = 0;   ///< decoded packets that differ from what was packed: must stay 0
  std::uint64_t base_commands = 0;
  std::uint64_t base_errors = 0;
  std::uint64_t sonar_pings = 0;
  std::uint64_t cycles = 0;               ///< sensor packets decoded by the host
  std::uint64_t events = 0;
  LinkCounters& operator+=(const LinkCounters& o);
};

class RobotWorld final : public World {
public:
  explicit RobotWorld(WorldModel model, TraceSink* trace = nullptr);
  ~RobotWorld() override;
  RobotWorld(const RobotWorld&) = delete;
  RobotWorld& operator=(const RobotWorld&) = delete;

  TrialResult run_trial(const TrialContext& ctx, Agent& agent) override;

  [[nodiscard]] const WorldModel& model() const { return model_; }
  [[nodiscard]] const LinkCounters& last_counters() const { return counters_; }
  /// The robot's pose when the last trial ended.
  [[nodiscard]] const Pose& last_pose() const { return last_pose_; }
  /// The decoded sensor message the world would send with the robot at `pose` (no timing, no
  /// misses): for tests and calibration, never for the learner.
  [[nodiscard]] Percept sense_at(const Pose& pose) const;

  struct Trial; ///< the devices of one running trial

private:
  WorldModel model_;
  TraceSink* trace_;
  RngStream start_rng_;
  RngStream modem_rng_;
  std::vector<RngStream> sonar_rngs_;
  LinkCounters counters_{};
  Pose last_pose_{};
};

} // namespace dqlcs::devices
