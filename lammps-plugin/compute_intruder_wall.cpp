/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   compute intruder/wall

   compute ID group intruder/wall wall FACE|x POS|y POS axis x|y|z keyword values ...

   The group is the intruder: the atoms of one rigid body. Global vector
   (distance, velocity, force in the box's units; angles in radians):

     1-3   centre of mass x, y, z
     4     horizontal displacement from the release position along the
           wall normal, positive away from the wall
     5     vertical penetration: release z minus current z (positive down)
     6-8   centre-of-mass velocity vx, vy, vz
     9     rotation angle about the axis since release, right-handed about
           +axis, unwrapped (turns add up; the whole turns between two calls
           come from the angular velocity, so any call interval will do)
     10    angular velocity about +axis
     11    gap between the intruder's surface and the wall: distance from the
           centre of mass to the wall plane minus the radius
     12-14 force exerted by the wall on the intruder (first `walls` fix)
     15-17 total force exerted by the grains on the intruder
     18    number of grains touching the intruder
     19    1 if the intruder is at rest, else 0: by speed (speed < vrest for a
           time trest) or by drift (no point of it moved more than dmax from
           where it was, for a time trest)
     20    wall-clock seconds spent in this compute so far, mean over the ranks
           (for the overhead benchmark: its share of the run's loop time)
     21-23 force exerted by the floor on the intruder: the z lo planes of the
           fix wall/cell in `walls` (0 with fix wall/gran walls); its z
           component > 0 means the intruder lies on (or hits) the floor

   Keywords:
     wall xlo|xhi|ylo|yhi  a box face, or  wall x|y POS  a plane  (required)
     axis x|y|z            axis of the cylinder (required, parallel to the wall)
     radius R              radius for the gap (default: measured at release,
                           largest distance of an atom's surface from the axis)
     walls ID ...          fix wall/gran or wall/cell IDs with the `contacts`
                           keyword: the first is the wall above, all are walls
                           the intruder may touch; their forces are not grain
                           forces. A fix wall/cell counts plane by plane: if it
                           is the first, its plane on the compute's wall side
                           is the reported wall (wall xlo: its x lo plane;
                           wall x POS: its x plane at POS), and all its planes
                           count towards the walls' total
     rest vrest trest      at rest by speed (default 1.0e-3 m/s and 0.05 s in
     rest speed vrest trest  units si; required in any other unit style)
     rest drift dmax trest at rest by drift: the centre's displacement plus
                           radius times the rotation, measured from the
                           position at the window's start, stays <= dmax for
                           trest (vibration about a fixed position does not
                           count, as it does with a speed threshold)
     release X Y Z         release position (default: centre of mass at the
                           first invocation; the angle counts from there)

   Restart files keep the release state (release position, angle, rest
   timer: an internal fix STORE/GLOBAL, ID_COMPUTE_STORE): defined again with
   the same ID after read_restart, the compute goes on as if never stopped.

   Cost per call: a loop over the group's local atoms for the sums (one
   MPI_Allreduce), plus, for the contact count, a box test of the other local
   atoms against the intruder's bounding box and a bin grid of the intruder's
   local and ghost atoms (no neighbor list of its own).
------------------------------------------------------------------------- */

#include "compute_intruder_wall.h"

#include "fix_wall_cell.h"
#include "sphere_bins.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "fix_store_global.h"
#include "group.h"
#include "math_const.h"
#include "modify.h"
#include "platform.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using MathConst::MY_2PI;
using MathConst::MY_PI;

enum {
  XCM = 0, HORIZ = 3, PENETRATION, VCM, ANGLE = 8, OMEGA, GAP, FWALL, FGRAIN = 14,
  NTOUCH = 17, REST, SECONDS, FFLOOR, NVALUES = FFLOOR + 3
};

// the release state in the internal fix STORE/GLOBAL: a format version, then
// what compute_vector carries from call to call (doubles; the tracer's tag too)
enum {
  ST_VERSION = 0, ST_XREF = 1, ST_ORIGIN = 4, ST_TRACER = 7, ST_RADIUS, ST_SIDE, ST_ANGLE,
  ST_ANGLE_PREV, ST_ANGLE_SEEN, ST_REST_SINCE, ST_WDIM, ST_ADIM, ST_OMEGA_PREV, ST_TIME_PREV,
  ST_REST_ANCHOR, ST_REST_BY = ST_REST_ANCHOR + 4, ST_N
};
// 0: no release state taken yet; 1: without ST_OMEGA_PREV, ST_TIME_PREV (read, the
// first call after it unwraps by the nearest turn alone); 2: without
// ST_REST_ANCHOR, ST_REST_BY (read, by speed the rest timer goes on, by drift
// it starts again at the first call)
static constexpr double STATE_VERSION = 3.0;
static constexpr int ST_N_V1 = ST_OMEGA_PREV;
static constexpr int ST_N_V2 = ST_REST_ANCHOR;

// the sums reduced every call
enum {
  S_MASS = 0, S_MX = 1, S_MV = 4, S_L = 7, S_XX = 10, S_F = 16, S_FWALL = 19, S_FWALLS = 22,
  S_FGRAV = 25, S_TRACER = 28, S_TRACER_N = 31, S_TOUCH, S_SECONDS, S_FFLOOR, S_N = S_FFLOOR + 3
};

static const char *const KEYWORDS[] = {"wall", "axis", "radius", "walls", "rest", "release"};

static bool is_keyword(const char *s)
{
  for (auto kw : KEYWORDS)
    if (strcmp(s, kw) == 0) return true;
  return false;
}

static int dim_of(const char *s)
{
  if (strcmp(s, "x") == 0) return 0;
  if (strcmp(s, "y") == 0) return 1;
  if (strcmp(s, "z") == 0) return 2;
  return -1;
}

/* ---------------------------------------------------------------------- */

ComputeIntruderWall::ComputeIntruderWall(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg)
{
  vector_flag = 1;
  size_vector = NVALUES;
  extvector = 0;
  timeflag = 1;

  wdim = -1;
  wall_face = -1;
  wall_pos = 0.0;
  adim = -1;
  radius_given = -1.0;
  rest_by = REST_BY_SPEED;
  vrest = 1.0e-3;
  drest = 0.0;
  trest = 0.05;
  first = true;
  invoked_first_angle = false;
  bool release_given = false;
  bool rest_given = false;

  int iarg = 3;
  while (iarg < narg) {
    const char *kw = arg[iarg];
    if (strcmp(kw, "wall") == 0) {
      if (iarg + 1 >= narg) utils::missing_cmd_args(FLERR, "compute intruder/wall wall", error);
      const char *w = arg[iarg + 1];
      if (strcmp(w, "xlo") == 0 || strcmp(w, "xhi") == 0 || strcmp(w, "ylo") == 0 ||
          strcmp(w, "yhi") == 0) {
        wdim = (w[0] == 'x') ? 0 : 1;
        wall_face = (strcmp(w + 1, "lo") == 0) ? 0 : 1;
        iarg += 2;
      } else if (strcmp(w, "x") == 0 || strcmp(w, "y") == 0) {
        if (iarg + 2 >= narg) utils::missing_cmd_args(FLERR, "compute intruder/wall wall", error);
        wdim = dim_of(w);
        wall_pos = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
        iarg += 3;
      } else
        error->all(FLERR,
                   "Compute intruder/wall wall must be xlo, xhi, ylo, yhi, x POS or y POS, got {}",
                   w);
    } else if (strcmp(kw, "axis") == 0) {
      if (iarg + 1 >= narg) utils::missing_cmd_args(FLERR, "compute intruder/wall axis", error);
      adim = dim_of(arg[iarg + 1]);
      if (adim < 0) error->all(FLERR, "Compute intruder/wall axis must be x, y or z, got {}", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(kw, "radius") == 0) {
      if (iarg + 1 >= narg) utils::missing_cmd_args(FLERR, "compute intruder/wall radius", error);
      radius_given = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (radius_given <= 0.0)
        error->all(FLERR, "Compute intruder/wall radius must be > 0, got {}", radius_given);
      iarg += 2;
    } else if (strcmp(kw, "walls") == 0) {
      iarg++;
      while (iarg < narg && !is_keyword(arg[iarg])) wall_ids.emplace_back(arg[iarg++]);
      if (wall_ids.empty())
        error->all(FLERR, "Compute intruder/wall walls needs at least one fix wall/gran ID");
    } else if (strcmp(kw, "rest") == 0) {
      if (iarg + 1 >= narg) utils::missing_cmd_args(FLERR, "compute intruder/wall rest", error);
      // rest vrest trest (by speed), or rest speed|drift value trest
      const bool named = strcmp(arg[iarg + 1], "speed") == 0 || strcmp(arg[iarg + 1], "drift") == 0;
      if (named) rest_by = (arg[iarg + 1][0] == 'd') ? REST_BY_DRIFT : REST_BY_SPEED;
      const int ivalue = iarg + (named ? 2 : 1);
      if (ivalue + 1 >= narg) utils::missing_cmd_args(FLERR, "compute intruder/wall rest", error);
      const double value = utils::numeric(FLERR, arg[ivalue], false, lmp);
      trest = utils::numeric(FLERR, arg[ivalue + 1], false, lmp);
      if (rest_by == REST_BY_DRIFT) {
        drest = value;
        if (drest <= 0.0 || trest <= 0.0)
          error->all(FLERR, "Compute intruder/wall rest drift: need dmax > 0 and trest > 0, got {} {}",
                     drest, trest);
      } else {
        vrest = value;
        if (vrest <= 0.0 || trest < 0.0)
          error->all(FLERR, "Compute intruder/wall rest: need vrest > 0 and trest >= 0, got {} {}",
                     vrest, trest);
      }
      rest_given = true;
      iarg = ivalue + 2;
    } else if (strcmp(kw, "release") == 0) {
      if (iarg + 3 >= narg) utils::missing_cmd_args(FLERR, "compute intruder/wall release", error);
      for (int d = 0; d < 3; d++) xref[d] = utils::numeric(FLERR, arg[iarg + 1 + d], false, lmp);
      release_given = true;
      iarg += 4;
    } else
      error->all(FLERR, "Unknown compute intruder/wall keyword: {}", kw);
  }
  // the default thresholds are SI values (1 mm/s for 50 ms)
  if (!rest_given && strcmp(update->unit_style, "si") != 0)
    error->all(FLERR, "Compute intruder/wall: give rest vrest trest (speed and time units of units {}): "
               "the defaults 1.0e-3 and 0.05 are m/s and s, for units si", update->unit_style);

  if (wdim < 0) error->all(FLERR, "Compute intruder/wall requires keyword wall (xlo|xhi|ylo|yhi|x POS|y POS)");
  if (adim < 0) error->all(FLERR, "Compute intruder/wall requires keyword axis (x|y|z)");
  if (adim == wdim)
    error->all(FLERR, "Compute intruder/wall axis must lie in the wall plane (not along its normal)");
  if (wall_face >= 0 && domain->periodicity[wdim])
    error->all(FLERR, "Compute intruder/wall wall: box face {} is periodic, so it is no wall", arg[4]);
  if (group->count(igroup) == 0) error->all(FLERR, "Compute intruder/wall group {} is empty", arg[1]);
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "Compute intruder/wall requires atom style sphere (radius, rmass)");
  if (!release_given) xref[0] = xref[1] = xref[2] = 0.0;
  first_release_given = release_given;

  vector = new double[NVALUES];
  for (int i = 0; i < NVALUES; i++) vector[i] = 0.0;
  tracer = 0;
  angle = angle_prev_raw = 0.0;
  rest_since = -1.0;
  omega_prev = time_prev = NAN;
  radius = 0.0;
  side = 1;

  // created now, so that a restart file read before this command hands it
  // the release state (Modify::add_fix restores a STORE/GLOBAL of this ID)
  id_store = utils::strdup(std::string(id) + "_COMPUTE_STORE");
  store = dynamic_cast<FixStoreGlobal *>(
      modify->add_fix(fmt::format("{} {} STORE/GLOBAL {} 1", id_store, group->names[igroup], static_cast<int>(ST_N))));
  if (store->restart_reset) {
    store->restart_reset = 0;
    load_state();
  }
}

ComputeIntruderWall::~ComputeIntruderWall()
{
  // check nfix in case all fixes have already been deleted
  if (modify->nfix) modify->delete_fix(id_store);
  delete[] id_store;
  delete[] vector;
}

/* ----------------------------------------------------------------------
   the release state to and from the store: a run resumed from a restart
   file goes on measuring from the same release position, angle and rest timer
------------------------------------------------------------------------- */

void ComputeIntruderWall::save_state()
{
  double *st = store->vstore;
  st[ST_VERSION] = STATE_VERSION;
  for (int d = 0; d < 3; d++) {
    st[ST_XREF + d] = xref[d];
    st[ST_ORIGIN + d] = origin[d];
  }
  st[ST_TRACER] = static_cast<double>(tracer);
  st[ST_RADIUS] = radius;
  st[ST_SIDE] = side;
  st[ST_ANGLE] = angle;
  st[ST_ANGLE_PREV] = angle_prev_raw;
  st[ST_ANGLE_SEEN] = invoked_first_angle ? 1.0 : 0.0;
  st[ST_REST_SINCE] = rest_since;
  st[ST_WDIM] = wdim;
  st[ST_ADIM] = adim;
  st[ST_OMEGA_PREV] = omega_prev;
  st[ST_TIME_PREV] = time_prev;
  for (int k = 0; k < 4; k++) st[ST_REST_ANCHOR + k] = rest_anchor[k];
  st[ST_REST_BY] = rest_by;
}

void ComputeIntruderWall::load_state()
{
  const bool v1 = store->ncol == 1 && store->nrow == ST_N_V1 && store->vstore[ST_VERSION] == 1.0;
  const bool v2 = store->ncol == 1 && store->nrow == ST_N_V2 && store->vstore[ST_VERSION] == 2.0;
  if (store->ncol != 1 || (store->nrow != ST_N && !v1 && !v2))
    error->all(FLERR, "Compute intruder/wall {}: the restart file's state has {} values, this "
               "version keeps {}: resume with the version that wrote it", id, store->nrow * store->ncol, static_cast<int>(ST_N));
  const double *st = store->vstore;
  if (st[ST_VERSION] == 0.0) return;    // written before the first call: take it now
  if (st[ST_VERSION] != STATE_VERSION && !v1 && !v2)
    error->all(FLERR, "Compute intruder/wall {}: unknown state format {} in the restart file", id,
               st[ST_VERSION]);
  if (static_cast<int>(st[ST_WDIM]) != wdim || static_cast<int>(st[ST_ADIM]) != adim)
    error->all(FLERR, "Compute intruder/wall {}: the restart file's release state is for wall "
               "normal {} and axis {}, this compute has {} and {}: give the same wall and axis",
               id, "xyz"[static_cast<int>(st[ST_WDIM])], "xyz"[static_cast<int>(st[ST_ADIM])],
               "xyz"[wdim], "xyz"[adim]);
  for (int d = 0; d < 3; d++) {
    xref[d] = st[ST_XREF + d];
    origin[d] = st[ST_ORIGIN + d];
  }
  tracer = static_cast<tagint>(st[ST_TRACER]);
  radius = st[ST_RADIUS];
  side = static_cast<int>(st[ST_SIDE]);
  angle = st[ST_ANGLE];
  angle_prev_raw = st[ST_ANGLE_PREV];
  invoked_first_angle = st[ST_ANGLE_SEEN] != 0.0;
  rest_since = st[ST_REST_SINCE];
  omega_prev = v1 ? NAN : st[ST_OMEGA_PREV];
  time_prev = v1 ? NAN : st[ST_TIME_PREV];
  // a window of the other criterion, or a drift window without its anchor,
  // says nothing: it starts again at the first call
  const bool older = v1 || v2;
  const int rest_by_saved = older ? REST_BY_SPEED : static_cast<int>(st[ST_REST_BY]);
  if (rest_by_saved != rest_by) rest_since = -1.0;
  if (older)
    store->reset_global(ST_N, 1);    // saved in this version's layout from now on
  else
    for (int k = 0; k < 4; k++) rest_anchor[k] = st[ST_REST_ANCHOR + k];
  first = false;
}

/* ---------------------------------------------------------------------- */

void ComputeIntruderWall::init()
{
  wall_cols.clear();
  for (const auto &wid : wall_ids) {
    auto fix = modify->get_fix_by_id(wid);
    if (!fix) error->all(FLERR, "Compute intruder/wall walls: no fix with ID {}", wid);
    const bool first_wall = wall_cols.empty();
    const bool cell = utils::strmatch(fix->style, "^wall/cell$");
    if (!cell && !utils::strmatch(fix->style, "^wall/gran"))
      error->all(FLERR, "Compute intruder/wall walls: fix {} is {}, not wall/gran or wall/cell", wid,
                 fix->style);
    if (!fix->peratom_flag || fix->size_peratom_cols < 4)
      error->all(FLERR, "Compute intruder/wall walls: fix {} needs the keyword contacts", wid);
    if (!cell) {
      wall_cols.push_back({fix, 0, first_wall, false});
      continue;
    }
    // fix wall/cell: 4 columns per plane slot (xlo xhi ylo yhi zlo zhi)
    auto wc = dynamic_cast<FixWallCell *>(fix);
    int reported = -1;
    if (first_wall) {
      for (int s = 0; s < 2; s++) {
        if (!wc->has_plane(wdim, s)) continue;
        if (wall_face >= 0 ? s == wall_face
                           : std::fabs(wc->plane_position(wdim, s) - wall_pos) <=
                                 1e-12 * (1.0 + std::fabs(wall_pos)))
          reported = 2 * wdim + s;
      }
      if (reported < 0)
        error->all(FLERR,
                   "Compute intruder/wall walls: fix wall/cell {} has no {} plane at the wall "
                   "(wall {}): give it that plane, or list the wall's own fix first",
                   wid, "xy"[wdim],
                   wall_face >= 0 ? std::string(1, "xy"[wdim]) + (wall_face ? "hi" : "lo")
                                  : std::string(1, "xy"[wdim]) + " " + std::to_string(wall_pos));
    }
    for (int d = 0; d < 3; d++)
      for (int s = 0; s < 2; s++)
        if (wc->has_plane(d, s))
          wall_cols.push_back(
              {fix, FixWallCell::NCOL * (2 * d + s), 2 * d + s == reported, d == 2 && s == 0});
  }
  gravity_fixes.clear();
  gravity_vecs.clear();
  for (auto fix : modify->get_fix_by_style("^gravity")) {
    // gvec: the acceleration the fix applies (kept current by the fix)
    int dim;
    gravity_fixes.push_back(fix);
    gravity_vecs.push_back(static_cast<double *>(fix->extract("gvec", dim)));
  }
}

/* ---------------------------------------------------------------------- */

double ComputeIntruderWall::raw_angle(const double d[3]) const
{
  // in the plane normal to the axis, (b, c) = the next two axes cyclically:
  // a right-handed turn by t about +axis takes +b towards +c
  const int b = (adim + 1) % 3, c = (adim + 2) % 3;
  return atan2(d[c], d[b]);
}

/* ---------------------------------------------------------------------- */

void ComputeIntruderWall::check_rigid_body()
{
  // the group must be exactly one rigid body
  Fix *rigid = nullptr;
  for (auto fix : modify->get_fix_list())
    if (fix->rigid_flag && (fix->groupbit & groupbit) == groupbit) rigid = fix;
  int *mask = atom->mask;
  int bad = 0, body_lo = INT32_MAX, body_hi = -1;
  int *body = nullptr;
  if (rigid) {
    int dim;
    body = static_cast<int *>(rigid->extract("body", dim));
  }
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (!rigid || !(mask[i] & rigid->groupbit) || !body || body[i] < 0) {
      bad++;
      continue;
    }
    body_lo = std::min(body_lo, body[i]);
    body_hi = std::max(body_hi, body[i]);
  }
  int bad_all, lo_all, hi_all;
  MPI_Allreduce(&bad, &bad_all, 1, MPI_INT, MPI_SUM, world);
  MPI_Allreduce(&body_lo, &lo_all, 1, MPI_INT, MPI_MIN, world);
  MPI_Allreduce(&body_hi, &hi_all, 1, MPI_INT, MPI_MAX, world);
  if (!rigid || bad_all)
    error->all(FLERR, "Compute intruder/wall group {} is not a rigid body: define fix rigid or "
               "rigid/small on it before the run", group->names[igroup]);
  // fix rigid numbers bodies 0..n-1, fix rigid/small by the owning atom's tag:
  // either way all atoms of one body carry the same number
  if (lo_all != hi_all)
    error->all(FLERR, "Compute intruder/wall group {} spans more than one rigid body",
               group->names[igroup]);

}

/* ---------------------------------------------------------------------- */

void ComputeIntruderWall::take_release_state()
{
  double **x = atom->x;
  double *rad = atom->radius;
  imageint *image = atom->image;
  int *mask = atom->mask;

  const double masstotal = group->mass(igroup);
  double xcm[3];
  group->xcm(igroup, masstotal, xcm);
  if (!first_release_given)
    for (int d = 0; d < 3; d++) xref[d] = xcm[d];
  for (int d = 0; d < 3; d++) origin[d] = xcm[d];

  // radius of the body about its axis, and the tracer: the atom farthest from
  // the axis (ties to the lowest ID, so any number of ranks picks the same one)
  struct {
    double value;
    int tag;
  } mine = {-1.0, 0}, far;
  double rmax = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double u[3];
    domain->unmap(x[i], image[i], u);
    double dr2 = 0.0;
    for (int d = 0; d < 3; d++)
      if (d != adim) dr2 += (u[d] - xcm[d]) * (u[d] - xcm[d]);
    const double dr = sqrt(dr2);
    rmax = std::max(rmax, dr + rad[i]);
    // round so that round-off in xcm cannot change the pick
    const double key = std::round(dr * 1.0e9) * 1.0e-9;
    if (key > mine.value || (key == mine.value && atom->tag[i] < mine.tag)) {
      mine.value = key;
      mine.tag = static_cast<int>(atom->tag[i]);
    }
  }
  // MPI_MAXLOC returns the lowest index among equal values
  MPI_Allreduce(&mine, &far, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  tracer = far.tag;
  double rmax_all;
  MPI_Allreduce(&rmax, &rmax_all, 1, MPI_DOUBLE, MPI_MAX, world);
  radius = (radius_given > 0.0) ? radius_given : rmax_all;

  const double wpos = (wall_face < 0) ? wall_pos
      : (wall_face == 0 ? domain->boxlo[wdim] : domain->boxhi[wdim]);
  if (xcm[wdim] == wpos)
    error->all(FLERR, "Compute intruder/wall: the intruder's centre of mass lies on the wall plane");
  side = (xcm[wdim] > wpos) ? 1 : -1;
  angle = 0.0;
  rest_since = -1.0;
  omega_prev = time_prev = NAN;
  first = false;
  save_state();
}

/* ----------------------------------------------------------------------
   grains (atoms outside the group) that overlap an atom of the intruder;
   each grain is counted by the rank that owns it
------------------------------------------------------------------------- */

double ComputeIntruderWall::count_touching()
{
  double **x = atom->x;
  double *rad = atom->radius;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;

  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, rs = 0.0;
  int n = 0;
  for (int i = 0; i < nall; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int d = 0; d < 3; d++) {
      lo[d] = std::min(lo[d], x[i][d]);
      hi[d] = std::max(hi[d], x[i][d]);
    }
    rs = std::max(rs, rad[i]);
    n++;
  }
  if (n == 0) return 0.0;
  SphereBins bins;
  bins.setup(lo, hi, 4.0 * rs);
  for (int i = 0; i < nall; i++)
    if (mask[i] & groupbit) bins.add(x[i], rad[i]);

  int count = 0;
  for (int i = 0; i < nlocal; i++) {
    if (mask[i] & groupbit) continue;
    const double reach = rad[i] + rs;
    if (x[i][0] < lo[0] - reach || x[i][0] > hi[0] + reach || x[i][1] < lo[1] - reach ||
        x[i][1] > hi[1] + reach || x[i][2] < lo[2] - reach || x[i][2] > hi[2] + reach)
      continue;
    // touching = overlapping: exactly tangent spheres exert no force
    if (bins.overlaps(x[i], rad[i] * (1.0 - 1.0e-12))) count++;
  }
  return count;
}

/* ---------------------------------------------------------------------- */

void ComputeIntruderWall::compute_vector()
{
  const double t_start = platform::walltime();
  invoked_vector = update->ntimestep;
  // fix rigid shares its atom-to-body map only once it is set up: check here
  if (!body_checked) {
    check_rigid_body();
    body_checked = true;
  }
  if (first) take_release_state();

  double **x = atom->x, **v = atom->v, **f = atom->f;
  double *rmass = atom->rmass;
  imageint *image = atom->image;
  int *mask = atom->mask;

  double s[S_N] = {0.0};
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double m = rmass[i];
    double u[3];
    domain->unmap(x[i], image[i], u);
    for (int d = 0; d < 3; d++) u[d] -= origin[d];
    s[S_MASS] += m;
    for (int d = 0; d < 3; d++) {
      s[S_MX + d] += m * u[d];
      s[S_MV + d] += m * v[i][d];
      s[S_F + d] += f[i][d];
    }
    s[S_L + 0] += m * (u[1] * v[i][2] - u[2] * v[i][1]);
    s[S_L + 1] += m * (u[2] * v[i][0] - u[0] * v[i][2]);
    s[S_L + 2] += m * (u[0] * v[i][1] - u[1] * v[i][0]);
    s[S_XX + 0] += m * u[0] * u[0];
    s[S_XX + 1] += m * u[1] * u[1];
    s[S_XX + 2] += m * u[2] * u[2];
    s[S_XX + 3] += m * u[0] * u[1];
    s[S_XX + 4] += m * u[0] * u[2];
    s[S_XX + 5] += m * u[1] * u[2];
    for (const auto &w : wall_cols) {
      const double *c = w.fix->array_atom[i] + w.col;
      if (c[0] == 0.0) continue;
      for (int d = 0; d < 3; d++) {
        if (w.reported) s[S_FWALL + d] += c[1 + d];
        if (w.floor) s[S_FFLOOR + d] += c[1 + d];
        s[S_FWALLS + d] += c[1 + d];
      }
    }
    for (size_t g = 0; g < gravity_fixes.size(); g++)
      if (mask[i] & gravity_fixes[g]->groupbit)
        for (int k = 0; k < 3; k++) s[S_FGRAV + k] += m * gravity_vecs[g][k];
    if (atom->tag[i] == tracer) {
      for (int d = 0; d < 3; d++) s[S_TRACER + d] += u[d];
      s[S_TRACER_N] += 1.0;
    }
  }
  s[S_TOUCH] = count_touching();
  // this rank's time in the compute: earlier calls, and this one up to here
  s[S_SECONDS] = seconds + platform::walltime() - t_start;

  double all[S_N];
  MPI_Allreduce(s, all, S_N, MPI_DOUBLE, MPI_SUM, world);

  const double mass = all[S_MASS];
  double d[3], xcm[3], vcm[3];
  for (int k = 0; k < 3; k++) {
    d[k] = all[S_MX + k] / mass;    // centre of mass relative to origin
    xcm[k] = origin[k] + d[k];
    vcm[k] = all[S_MV + k] / mass;
  }

  // angular momentum and inertia tensor about the centre of mass
  double L[3] = {all[S_L] - mass * (d[1] * vcm[2] - d[2] * vcm[1]),
                 all[S_L + 1] - mass * (d[2] * vcm[0] - d[0] * vcm[2]),
                 all[S_L + 2] - mass * (d[0] * vcm[1] - d[1] * vcm[0])};
  const double sxx = all[S_XX] - mass * d[0] * d[0], syy = all[S_XX + 1] - mass * d[1] * d[1],
               szz = all[S_XX + 2] - mass * d[2] * d[2], sxy = all[S_XX + 3] - mass * d[0] * d[1],
               sxz = all[S_XX + 4] - mass * d[0] * d[2], syz = all[S_XX + 5] - mass * d[1] * d[2];
  const double I[3][3] = {{syy + szz, -sxy, -sxz}, {-sxy, sxx + szz, -syz}, {-sxz, -syz, sxx + syy}};
  // omega = I^-1 L by Cramer's rule (I is symmetric positive definite)
  const double det = I[0][0] * (I[1][1] * I[2][2] - I[1][2] * I[2][1]) -
      I[0][1] * (I[1][0] * I[2][2] - I[1][2] * I[2][0]) +
      I[0][2] * (I[1][0] * I[2][1] - I[1][1] * I[2][0]);
  double omega[3] = {0.0, 0.0, 0.0};
  if (det > 0.0) {
    for (int k = 0; k < 3; k++) {
      double M[3][3];
      for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) M[r][c] = (c == k) ? L[r] : I[r][c];
      omega[k] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                  M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                  M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
    }
  }

  const double now = update->atime + (update->ntimestep - update->atimestep) * update->dt;

  // rotation: direction of the tracer atom from the centre of mass, unwrapped
  if (all[S_TRACER_N] > 0.0) {
    double t[3];
    for (int k = 0; k < 3; k++) t[k] = all[S_TRACER + k] - d[k];
    const double raw = raw_angle(t);
    if (invoked_first_angle) {
      // the change of direction in (-pi, pi], plus the whole turns that the
      // angular velocity says passed since the last call (trapezoid rule):
      // none when called at least every half turn, so then the nearest turn;
      // right at any call interval while the spin changes smoothly
      double step = raw - angle_prev_raw;
      step -= MY_2PI * std::floor((step + MY_PI) / MY_2PI);
      if (std::isfinite(omega_prev) && std::isfinite(time_prev)) {
        const double expected = 0.5 * (omega_prev + omega[adim]) * (now - time_prev);
        step += MY_2PI * std::round((expected - step) / MY_2PI);
      }
      angle += step;
    }
    angle_prev_raw = raw;
    invoked_first_angle = true;
  }

  const double wpos = (wall_face < 0) ? wall_pos
      : (wall_face == 0 ? domain->boxlo[wdim] : domain->boxhi[wdim]);

  for (int k = 0; k < 3; k++) {
    vector[XCM + k] = xcm[k];
    vector[VCM + k] = vcm[k];
    vector[FWALL + k] = all[S_FWALL + k];
    vector[FGRAIN + k] = all[S_F + k] - all[S_FWALLS + k] - all[S_FGRAV + k];
    vector[FFLOOR + k] = all[S_FFLOOR + k];
  }
  vector[HORIZ] = side * (xcm[wdim] - xref[wdim]);
  vector[PENETRATION] = xref[2] - xcm[2];
  vector[ANGLE] = angle;
  vector[OMEGA] = omega[adim];
  vector[GAP] = side * (xcm[wdim] - wpos) - radius;
  vector[NTOUCH] = all[S_TOUCH];

  omega_prev = omega[adim];
  time_prev = now;

  if (rest_by == REST_BY_SPEED) {
    // at rest: speed below vrest for trest without a break
    const double speed = sqrt(vcm[0] * vcm[0] + vcm[1] * vcm[1] + vcm[2] * vcm[2]);
    if (speed < vrest) {
      if (rest_since < 0.0) rest_since = now;
    } else
      rest_since = -1.0;
  } else {
    // at rest: no point of the body farther than drest from where it was at
    // the window's start (rest_since); a longer move starts the window again
    double drift = radius * std::fabs(angle - rest_anchor[3]);
    double dx2 = 0.0;
    for (int k = 0; k < 3; k++) dx2 += (xcm[k] - rest_anchor[k]) * (xcm[k] - rest_anchor[k]);
    drift += sqrt(dx2);
    if (rest_since < 0.0 || drift > drest) {
      rest_since = now;
      for (int k = 0; k < 3; k++) rest_anchor[k] = xcm[k];
      rest_anchor[3] = angle;
    }
  }
  vector[REST] = (rest_since >= 0.0 && now - rest_since >= trest) ? 1.0 : 0.0;
  vector[SECONDS] = all[S_SECONDS] / comm->nprocs;
  save_state();
  seconds += platform::walltime() - t_start;
}
