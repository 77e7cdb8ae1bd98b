/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* -*- c++ -*- ----------------------------------------------------------
   fix pour/uniform: batch pouring of polydisperse spheres into a zone that
   rides a constant gap above the bed's free surface, with a kinetic-energy
   stop criterion. Part of the Hele-Shaw intruder plugin (heleshawplugin.so).
------------------------------------------------------------------------- */

#ifndef LMP_FIX_POUR_UNIFORM_H
#define LMP_FIX_POUR_UNIFORM_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixPourUniform : public Fix {
 public:
  FixPourUniform(class LAMMPS *, int, char **);
  ~FixPourUniform() override;
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void pre_exchange() override;
  void end_of_step() override;
  void post_run() override;
  void reset_dt() override;
  double compute_vector(int) override;
  void *extract(const char *, int &) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  void next_batch_now();
  void check_state();
  double seconds = 0.0;    // wall-clock time spent in the fix's own work on this rank

  // settings
  bigint ntotal;           // grains to insert in all
  int ntype, seed;
  double rlo, rhi;         // radius range (uniform)
  double dlo, dhi;         // density range (uniform)
  char *idregion;
  double fxlo, fxhi, fylo, fyhi, floor_z;    // footprint (block region) and floor
  double gap, thickness;                     // zone: bottom = surface + gap
  int period_style;                          // free-fall time (default), time or steps
  double period_time;
  bigint period_steps;
  int clearflag;                             // also wait for the zone to be clear
  double volfrac;
  int nper_fixed;                            // batch size by count (0: by volfrac)
  int maxattempt;
  double vxlo, vxhi, vylo, vyhi, vz;
  double vz_last;                            // the last batch's vz (default: vz)
  bigint land_steps;                         // the last batch's time to land
  double ke_stop;                            // <0: no stop criterion
  double column_width, vrest;                // free-surface estimate
  int maxfail;                               // empty batches in a row before an error

  // state (saved in restart files)
  bigint ninserted, nbatch;
  bigint next_batch;       // step of the next batch
  bigint last_batch;       // step of the last batch
  bigint wait_start;       // step the current wait for a clear zone began (-1: none)
  double surface;          // free-surface estimate, never decreasing
  tagint batch_tag0;       // grains with larger IDs came in the last batch
  double ke_last;          // kinetic energy at the last check
  int done;                // all in and KE below threshold
  int nfail_streak;
  int halted;

  int nper;                // grains per batch
  int warned_short, warned_wait;
  class RanPark *random;
  double grav;
  double oneradius;    // returned by extract("radius")

  void options(int, char **);
  void update_surface();
  double zone_bottom() const { return surface + gap; }
  int zone_occupied();
  void insert_batch();
  double kinetic_energy();
  void gather_near(double zlo, double zhi, double reach, std::vector<double> &near);
  bigint fall_steps(double vz0);
  bigint flight_steps() const { return ninserted < ntotal ? period_steps : land_steps; }
};

}    // namespace LAMMPS_NS

#endif
