#include "telegrasp/driver/hand_driver.hpp"

#include <algorithm>

namespace telegrasp {

void copy_state(const HandDriverState& from, HandDriverState& to) noexcept {
  to.t_s = from.t_s;
  to.seq = from.seq;
  to.actuators = from.actuators;  // Eigen reuses the storage when the sizes match
  to.q = from.q;
  if (to.tactile_raw.size() != from.tactile_raw.size()) to.tactile_raw = from.tactile_raw;
  else std::copy(from.tactile_raw.begin(), from.tactile_raw.end(), to.tactile_raw.begin());
  to.tactile_seq = from.tactile_seq;
  to.tactile_t_s = from.tactile_t_s;
  to.ready = from.ready;
  to.fault = from.fault;
}

}  // namespace telegrasp
