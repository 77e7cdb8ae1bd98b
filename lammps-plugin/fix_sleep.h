/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* -*- c++ -*- ----------------------------------------------------------
   fix sleep: grains at rest are not integrated, and contacts between two
   of them are not computed (their history is kept), until something
   touches or loads them.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_SLEEP_H
#define LMP_FIX_SLEEP_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixSleep : public Fix {
 public:
  FixSleep(class LAMMPS *, int, char **);
  ~FixSleep() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup(int) override;
  void pre_force(int) override;
  void end_of_step() override;
  void reset_dt() override;
  void *extract(const char *, int &) override;
  double compute_scalar() override;
  double compute_vector(int) override;
  double memory_usage() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  int sleepbit;    // bit of the group of sleeping atoms in atom->mask
  int awakebit;    // bit of the group of the group's awake atoms (ID_awake)

 private:
  double speed;          // slow below this speed (and surface speed of spin); a faster grain wakes
  double sleep_time;     // slow and steady this long: asleep
  double force_frac;     // a sleeper's load unchanged within this fraction of its weight (torque: times its radius)
  double steady_frac;    // steady: net force (torque) below this fraction of its weight (times its radius)
  bool speed_set, time_set;
  int scan;              // side of the contacts the touch test runs over (SCAN_*)
  char *idregion;        // keyword awake: grains in this region stay awake (nullptr: none)
  class Region *region;
  double gmag;           // |g| of the fix gravity (force per mass units)
  double gawake[3];      // the acceleration of the fixes gravity on ID_awake only (they skip sleepers)
  bool zero_sleepers;    // another fix integrates or pushes the group's atoms: sleepers' v, f zeroed each step
  int zero_reported;     // zero_sleepers as last printed (-1: not yet)
  bigint nsleep;         // sleep_time in steps

  // per atom (owned; exchanged and in restart files)
  double *slow;          // steps slow and steady so far (awake atoms; one short of sleep while a waker touches)
  double **loadtest;     // a sleeper's reference force and torque, against which its load is tested
                         // ([0..5]), and its load minus them at its last test, kept when the
                         // reference moves ([6..11])
  double *changed;       // step from which the atom's state differs (its contacts' computed status)
  // per atom, owned and ghost, within one step
  double *request;       // wake (pre_force) or re-reference (then) requested by a neighbour
  int *reref;            // take a new reference at this step's end instead of testing
  int *waker;            // awake and faster than speed, or outside the group: wakes what it touches
  double *nearchange;    // a neighbour (full list) changed state at this step
  // per owned atom, across steps: 1 for a sleeper none of whose neighbours
  // (full list) is awake, so the pair style skips its row; current for
  // this step's forces from pre_force to end_of_step (quiet_step)
  int *quiet;
  // between list builds the per-step work goes over lists of owned atoms:
  // those visited at the step's end (every awake atom of the group, every
  // sleeper whose row is not quiet, any that changes or takes a new
  // reference), those outside the group (always wakers), those whose state
  // changed for this step and for the next; request and nearchange stay
  // zero but at the marked atoms (owned or ghost)
  std::vector<int> visits, outside, changed_now, changed_next, marked, reref_list;
  int *visiting;         // 1: in visits
  bigint quiet_step;     // step of the last pre_force that updated quiet (-1: none valid)
  bool quiet_current;    // quiet holds this step's states (pre_force to end_of_step)
  int reverse_size;      // values per atom in the next reverse communication (1 or 2)
  bigint lists_step;     // step of the last pre_force, whose lists run on (-1: found anew)
  double asleep_count, asleep_neighs;    // owned sleepers, and their neighbors (full list)
  std::vector<int> candidates;    // owned grains that may fall asleep at this step's end
  int nmax_request;

  class NeighList *list;
  int sleepgroup, awakegroup;

  bigint nfell, nwoke_touch, nwoke_force, nwoke_region;    // this rank, this run
  double counts[5];

  void set_asleep(int, bool);    // the sleep and awake bits and the per-atom vector
  void grow_request();
  void request_touching_sleepers(int, double *near = nullptr);
  void mark(int);
  void clear_marks();
  void visit(int);
  void rebuild_lists();
  void change_state(int, bool, bigint);
  void request_reref(int);
  void update_quiet(bool);
  int quiet_row(int) const;
  bool shares_atoms(class Fix *) const;
  bool touched_by_waker(int);
  bool in_region(int) const;
  void wake_by_touch(int);
  void derive_defaults();
  bool derived;          // speed and time known (from the grains once the group holds any)
};

}    // namespace LAMMPS_NS

#endif
