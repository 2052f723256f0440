#include "dqlcs/devices/estop_monitor.hpp"

namespace dqlcs::devices {

void EstopMonitor::on_event(std::uint32_t, std::uint64_t) {
  base_.advance_to(sched_.now());
  if (clearance(map_, base_.pose().position, radius_m_) <= def_.clearance_m) {
    trace_.instant(Phase::estop, sched_.now());
    line_.estop_interrupt();
    return;
  }
  sched_.schedule_in(def_.poll, *this, 0, 0, Priority::interrupt);
}

} // namespace dqlcs::devices
