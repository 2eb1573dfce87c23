/* boot_bed.h: the boot bed, one definition for the run's start figures (run.c) and the filling
 * observer's series (filling.c): the particles whose centre lies below the boot drum's axis
 * (z < 0, the trough the buckets dig). Private to coupling/src/lib. */
#ifndef ELEVSIM_CPL_BOOT_BED_H
#define ELEVSIM_CPL_BOOT_BED_H

#include <stddef.h>

#include <dem/particle.h>

/* Is particle i of v in the boot bed? */
static inline int cpl_in_boot_bed(const dem_particle_view *v, size_t i) { return v->z[i] < 0; }

/* Mass of the boot bed [kg]. */
static inline double cpl_boot_bed_kg(const dem_particle_view *v)
{
    double m = 0;
    for (size_t i = 0; i < v->n; i++)
        if (cpl_in_boot_bed(v, i)) m += v->m[i];
    return m;
}

#endif
