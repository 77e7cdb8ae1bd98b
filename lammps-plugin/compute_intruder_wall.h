/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* -*- c++ -*- ----------------------------------------------------------
   compute intruder/wall: trajectory of a rigid intruder next to a plane
   wall (displacements, velocities, rotation, gap, wall and grain forces,
   contacts, at-rest flag). Part of the Hele-Shaw intruder plugin.
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_INTRUDER_WALL_H
#define LMP_COMPUTE_INTRUDER_WALL_H

#include "compute.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class ComputeIntruderWall : public Compute {
 public:
  ComputeIntruderWall(class LAMMPS *, int, char **);
  ~ComputeIntruderWall() override;
  void init() override;
  void compute_vector() override;

 private:
  int wdim;               // wall normal: 0 (x) or 1 (y)
  int wall_face;          // -1: plane given; 0/1: box face lo/hi
  double wall_pos;        // wall plane coordinate
  int side;               // +1: intruder on the high side of the wall, -1: low side
  int adim;               // axis of the cylinder: 0, 1, 2
  double radius_given;    // < 0: measured from the atoms
  double radius;          // used for the gap
  enum { REST_BY_SPEED, REST_BY_DRIFT };
  int rest_by;            // what decides at rest
  double vrest, trest;    // by speed: below vrest for a time trest
  double drest;           // by drift: within drest of the anchor for trest
  std::vector<std::string> wall_ids;    // fix wall/gran or wall/cell ... contacts; the first is "the wall"
  // per-atom contact columns of the walls: flag, fx, fy, fz from column col;
  // reported: the wall's own (fix wall/gran: the first fix; wall/cell: one plane)
  struct WallColumns {
    class Fix *fix;
    int col;
    bool reported;    // the wall whose force is reported (12-14)
    bool floor;       // a floor plane (z lo of a fix wall/cell; 21-23)
  };
  std::vector<WallColumns> wall_cols;
  std::vector<class Fix *> gravity_fixes;
  std::vector<double *> gravity_vecs;

  bool first;              // release state not yet taken
  bool body_checked = false;    // the group checked to be one rigid body
  bool first_release_given;
  bool invoked_first_angle;
  double xref[3];          // release centre of mass
  double origin[3];        // reference point for the sums (limits cancellation)
  tagint tracer;           // atom whose direction from the axis gives the angle
  double angle_prev_raw, angle;
  double omega_prev, time_prev;    // angular velocity about the axis and time at the last call
  double rest_since;       // start of the at-rest window (-1: none; by speed: moving)
  double rest_anchor[4] = {0.0, 0.0, 0.0, 0.0};    // by drift: centre x, y, z and angle at rest_since
  double seconds = 0.0;    // wall-clock time spent in compute_vector on this rank

  // the release state, kept in an internal fix STORE/GLOBAL so that restart
  // files carry it (as compute msd keeps its origins in a fix STORE/ATOM)
  char *id_store;
  class FixStoreGlobal *store;
  void save_state();
  void load_state();

  void take_release_state();
  void check_rigid_body();
  double raw_angle(const double d[3]) const;
  double count_touching();
};

}    // namespace LAMMPS_NS

#endif
