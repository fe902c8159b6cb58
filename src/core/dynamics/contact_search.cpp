#include "terrain_speed_arbiter/core/dynamics/tyre_contact.h"

#include <vector>

namespace tsa {

// The inverse squared segment lengths that the contact search (contact_search_internal.h) reads.
void ComputeInverseSegmentLength2(const double* z, int count, double dx_m, std::vector<double>* inverse) {
  inverse->resize(count >= 2 ? count - 1 : 0);
  for (int k = 0; k + 1 < count; ++k) {
    const double dz = z[k + 1] - z[k];
    (*inverse)[k] = 1.0 / (dx_m * dx_m + dz * dz);
  }
}

}  // namespace tsa
