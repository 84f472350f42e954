#include "tractor_coop_core/sim/TractorSums.hpp"

#include <cmath>

namespace tractor_coop {

void TractorSums::addLateral(double e, bool on_pass) {
  if (on_pass) {
    lat_sq_pass += e * e;
    ++lat_n_pass;
  } else {
    lat_sq_turn += e * e;
    ++lat_n_turn;
  }
}

void TractorSums::addTurn(double duration, double held) {
  turn_time_sum += duration;
  turn_held_sum += held;
  ++turns_done;
}

void TractorSums::finish(TractorMetrics& m) const {
  m.lateral_rms_pass = lat_n_pass ? std::sqrt(lat_sq_pass / static_cast<double>(lat_n_pass)) : 0.0;
  m.lateral_rms_turn = lat_n_turn ? std::sqrt(lat_sq_turn / static_cast<double>(lat_n_turn)) : 0.0;
  double sum = 0.0;
  for (double w : m.wait_per_turn) sum += w;
  m.mean_wait_per_turn = m.wait_per_turn.empty() ? 0.0 : sum / static_cast<double>(m.wait_per_turn.size());
  m.turn_time_mean = turns_done ? turn_time_sum / turns_done : 0.0;
  m.turn_drive_time_mean = turns_done ? (turn_time_sum - turn_held_sum) / turns_done : 0.0;
}

}  // namespace tractor_coop
