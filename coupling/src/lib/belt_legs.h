/* belt_legs.h (internal): the belt on the legs as DEM parts, for cpl_sim.
 *
 * Without them the DEM has the belt only on the drums: between the drums a sphere can cross the
 * belt's own plane (in the shaped-boot scooping at 1.58 m/s, 300-580 of the 10 000 spheres sat
 * inside the belt line within the belt's width), and one that falls onto the boot drum beside
 * the tangent point is crushed by the next bucket's back plate (overlap 1.07 R, 1-ms bucket
 * forces of 170-315 N, passes with negative work).
 *
 * Each free span is M + 1 boxes, one per interval of the drive's span grid (z_g = g H / (M + 1),
 * g = 0 .. M + 1): the outer face on the chord of the drive's deflected span w between two grid
 * points, face_m outward of the pitch line, the box back_m deep inward, as wide as the belt.
 * Every exchange places them at the drive's span state and gives them the belt's material
 * velocity (along the span at the leg's mean node speed, plus the deflection's rate), so the
 * belt surface the particles touch is the drive's own belt. The particles' loads on them (the
 * interval's mean) go back to the drive as span loads (drive_set_span_loads): along the belt
 * per leg, across at the grid points (a segment's force and moment as forces at its two ends,
 * whose work equals the segment's). The end faces of the boxes lie inside the drums. */
#ifndef ELEVSIM_CPL_BELT_LEGS_H
#define ELEVSIM_CPL_BELT_LEGS_H

#include <cpl/sim.h>
#include <dem/ctx.h>
#include <drive/drive.h>

typedef struct cpl_legs cpl_legs;

/* Create the 2 (M + 1) parts in d (up leg first) from the drive's geometry and span grid;
 * *out NULL when cfg->on is 0. DEM_E_* from the solver, or DEM_E_NOMEM. */
int cpl_legs_create(dem_ctx *d, const drive_ctx *drive, const cpl_belt_legs *cfg,
                    cpl_legs **out);
void cpl_legs_free(cpl_legs **legs);
/* Place the parts for the coming interval: at the drive's span state (w = 0 with
 * prescribed_v > 0, which is then the speed), at rest when at_rest. Zeroes the interval's
 * load sums. DEM_E_* from the solver. */
int cpl_legs_place(cpl_legs *L, dem_ctx *d, const drive_ctx *drive, double prescribed_v,
                   int at_rest);
/* After each DEM step of the interval: add the particles' loads and the parts' work on them. */
void cpl_legs_step(cpl_legs *L, const dem_ctx *d, double dt);
/* After m steps: the interval's mean loads to the drive as span loads. DRIVE_E_*. */
int cpl_legs_feed(cpl_legs *L, drive_ctx *drive, int m);
/* Work of the leg parts on the particles since creation or the last reset [J]. */
double cpl_legs_work(const cpl_legs *L);
void cpl_legs_reset_work(cpl_legs *L);
/* Set the work counter (a checkpoint's value). */
void cpl_legs_set_work(cpl_legs *L, double work_J);
/* Take out of the DEM the free spheres whose centre lies inside the belt loop (within the
 * belt's width, between the legs' inner faces and outside the drums): there the belt runs onto
 * each drum (the up leg at the head, the down leg at the boot) and drags them into the nip
 * between its back and the drum, where two rigid surfaces close on them; the belt would lift
 * over them, which these parts cannot. *n and *mass_kg: what was taken now. DEM_E_*. */
int cpl_legs_take_inside(cpl_legs *L, dem_ctx *d, long *n, double *mass_kg);
/* First part index and parts per leg. */
void cpl_legs_parts(const cpl_legs *L, int *first, int *per_leg);

#endif
