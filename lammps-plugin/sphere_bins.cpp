/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

#include "sphere_bins.h"

#include <algorithm>
#include <cmath>

using namespace LAMMPS_NS;

// A grid larger than this is coarsened: bins only need to be at least binsize.
static constexpr double MAXBINS = 4.0e6;

void SphereBins::setup(const double lo_in[3], const double hi_in[3], double binsize)
{
  double len[3];
  for (int d = 0; d < 3; d++) {
    lo[d] = lo_in[d];
    len[d] = std::max(hi_in[d] - lo_in[d], binsize);
  }
  double b = binsize;
  while ((len[0] / b) * (len[1] / b) * (len[2] / b) > MAXBINS) b *= 1.5;
  inv = 1.0 / b;
  for (int d = 0; d < 3; d++) nb[d] = std::max(1, static_cast<int>(std::ceil(len[d] * inv)));
  head.assign(static_cast<size_t>(nb[0]) * nb[1] * nb[2], -1);
  next.clear();
  rmax = 0.0;
  pos.clear();
  rad.clear();
}

int SphereBins::bin_index(const double x[3], int idx[3]) const
{
  for (int d = 0; d < 3; d++) {
    // spheres outside the grid go to its edge bins: still found by neighbours
    int i = static_cast<int>(std::floor((x[d] - lo[d]) * inv));
    idx[d] = std::min(std::max(i, 0), nb[d] - 1);
  }
  return (idx[2] * nb[1] + idx[1]) * nb[0] + idx[0];
}

void SphereBins::add(const double x[3], double r)
{
  int idx[3];
  const int b = bin_index(x, idx);
  const int n = size();
  pos.insert(pos.end(), x, x + 3);
  rad.push_back(r);
  rmax = std::max(rmax, r);
  next.push_back(head[b]);
  head[b] = n;
}

bool SphereBins::overlaps(const double x[3], double r) const
{
  int idx[3];
  bin_index(x, idx);
  const int s = std::max(1, static_cast<int>(std::ceil((r + rmax) * inv)));
  for (int k = std::max(idx[2] - s, 0); k <= std::min(idx[2] + s, nb[2] - 1); k++)
    for (int j = std::max(idx[1] - s, 0); j <= std::min(idx[1] + s, nb[1] - 1); j++)
      for (int i = std::max(idx[0] - s, 0); i <= std::min(idx[0] + s, nb[0] - 1); i++)
        for (int m = head[(k * nb[1] + j) * nb[0] + i]; m >= 0; m = next[m]) {
          const double dx = x[0] - pos[3 * m];
          const double dy = x[1] - pos[3 * m + 1];
          const double dz = x[2] - pos[3 * m + 2];
          const double rsum = r + rad[m];
          if (dx * dx + dy * dy + dz * dz <= rsum * rsum) return true;
        }
  return false;
}
