#pragma once
// A run that cannot go on: names the step, the particle (stable id) or pair, and the
// quantity at fault, so that the user can find it in the last snapshot.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace wetbed {

class SimulationError : public std::runtime_error {
 public:
  SimulationError(std::int64_t step, const std::string& what)
      : std::runtime_error("step " + std::to_string(step) + ": " + what), step_(step) {}
  std::int64_t step() const { return step_; }

 private:
  std::int64_t step_;
};

}  // namespace wetbed
