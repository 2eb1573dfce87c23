/* cpl/case.h: the coupling settings every coupled run (run, fill, synth --coupled, the
 * discharge sweep) builds from an elevator case (mdl/elevator.h) in the same way, so that a case
 * key (wear, drum parts, the belt on the legs) reaches all of them. The drive train of a case is
 * mdl_elevator_drive_create's. */
#ifndef ELEVSIM_CPL_CASE_H
#define ELEVSIM_CPL_CASE_H

#include <cpl/sim.h>
#include <mdl/elevator.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The coupling settings of case S: bucket mesh and material, the case's exchange interval,
 * wear on the buckets, the boot and head drum parts and the belt on the legs; the case keeps
 * the DEM (borrow_dem). */
cpl_settings cpl_case_settings(const mdl_elevator_settings *S);

#ifdef __cplusplus
}
#endif
#endif
