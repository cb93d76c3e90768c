#pragma once
// The dry pair pass written for the vector units: every pair of a block runs the whole
// linear spring-dashpot law of kernels/contact.hpp without a branch, and a select keeps
// what the scalar law's branches would keep. Lane by lane these are the same IEEE
// operations in the same order as kernels::normal_contact_force and
// kernels::tangential_contact_force, so the results are the same bits (test
// DryContacts.MatchTheScalarLawToTheBit); the compiler turns the loop into SIMD code for
// whatever the target has (SSE2 .. AVX-512), with gathers for the members' state.
#include <cstddef>
#include <cstdint>

namespace wetbed {

struct PairForce;

struct DryContactArgs {
  // Particle state (structure of arrays).
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *radius, *mass;
  const std::int32_t* id;
  // The pair list; pair k's table slot is k.
  const std::int32_t *first, *second;
  // The pair table's springs (lower id's side) and flags, by slot.
  double *spring_x, *spring_y, *spring_z;
  std::uint8_t* flags;
  PairForce* force;
  // Particle-particle constants (engine/contact_model.hpp).
  double k_n, k_t, mu, eta_n_per_sqrt_m, eta_t_per_sqrt_m;
  double spring_dt;
};

// Pairs [begin, end). Returns the normal clamps;
// `worst_fraction` / `worst_pair` get the largest overlap / smaller radius of the block
// and its pair (the first one, as the scalar pass finds it), or stay as given when no
// pair overlaps more.
std::int64_t dry_contacts(const DryContactArgs& a, std::size_t begin, std::size_t end,
                          double& worst_fraction, std::int64_t& worst_pair);

}  // namespace wetbed
