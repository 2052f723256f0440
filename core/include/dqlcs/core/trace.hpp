#pragma once
// A sink for what the timed world does: spans (a transmission, a ping, a hold) and instants
// (a decision), each on a named track (one per device). The default sink drops everything.
#include "dqlcs/core/sim_time.hpp"

#include <string_view>

namespace dqlcs {

class TraceSink {
public:
  virtual ~TraceSink() = default;
  /// `name` ran on `track` from `start` to `end`; `detail` is a short free-form argument.
  virtual void span(std::string_view track, std::string_view name, SimTime start, SimTime end,
                    std::string_view detail) = 0;
  virtual void instant(std::string_view track, std::string_view name, SimTime at, std::string_view detail) = 0;
};

} // namespace dqlcs
