/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* -*- c++ -*- ----------------------------------------------------------
   SphereBins: a uniform grid of spheres for overlap queries, so that
   inserting n grains next to m existing ones costs O(n + m), not O(n m).
------------------------------------------------------------------------- */

#ifndef LMP_SPHERE_BINS_H
#define LMP_SPHERE_BINS_H

#include <vector>

namespace LAMMPS_NS {

class SphereBins {
 public:
  // Grid over [lo, hi]. A query scans the bins within r + (largest stored
  // radius) of the point: with binsize >= that sum, the 27 neighbours.
  void setup(const double lo[3], const double hi[3], double binsize);
  void add(const double x[3], double r);
  // True if a sphere at x of radius r touches or overlaps any stored one.
  bool overlaps(const double x[3], double r) const;
  int size() const { return static_cast<int>(rad.size()); }

 private:
  double lo[3], inv, rmax;
  int nb[3];
  std::vector<int> head, next;
  std::vector<double> pos, rad;
  int bin_index(const double x[3], int idx[3]) const;
};

}    // namespace LAMMPS_NS

#endif
