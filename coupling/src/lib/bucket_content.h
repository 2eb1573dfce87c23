/* bucket_content.h: what a bucket holds, one test for the run's and the filling observer's
 * figures (k_phi = m / (rho_v V_k), the content lifted, the entry speed v_1): the particles
 * whose centre lies inside the bucket's interior below its brim (the closed cup of its mesh,
 * mdl/bucket_volume.h), or up to heap_m above the brim judged on the brim's cross-section; V_k
 * is the interior's volume below the brim; the bucket pitch is the belt's pitch-line length
 * over the number of buckets (eq 4.1's t_k). Private to coupling/src/lib. */
#ifndef ELEVSIM_CPL_BUCKET_CONTENT_H
#define ELEVSIM_CPL_BUCKET_CONTENT_H

#include <stddef.h>

#include <dem/particle.h>
#include <mdl/bucket_volume.h>

typedef struct {
    mdl_ctx *mctx;
    mdl_bucket_volume *bv;
    double Vk;    /* interior volume below the brim [m^3] */
    double brim;  /* brim level in the bucket frame [m] */
    double reach; /* farthest mesh vertex from the bucket origin [m] */
    double heap;  /* counted above the brim [m], >= 0 */
} cpl_bucket_content;

/* The interior of the bucket mesh (bucket frame, z up at the attachment). 0, or -1 with the
 * reason in err (an open surface, no mesh, out of memory). */
int cpl_bucket_content_init(cpl_bucket_content *c, const double *vert, size_t nv, const int *tri,
                            size_t nt, double heap_m, char *err, size_t errlen);
void cpl_bucket_content_free(cpl_bucket_content *c);

/* Mass [kg] and count of the particles of v inside the bucket at pose (p, R) (R column-major
 * bucket -> world, as dem_part_get_pose); 0 for a content test whose init failed. each (may
 * be NULL) is called with every particle counted, in view order. */
double cpl_bucket_content_of(const cpl_bucket_content *c, const double p[3], const double R[9],
                             const dem_particle_view *v, long *count,
                             void (*each)(void *u, const dem_particle_view *v, size_t i),
                             void *u);

/* eq 4.1's bucket pitch t_k [m]: the belt's pitch-line length over the buckets (0 if none). */
static inline double cpl_bucket_pitch_m(double belt_length_m, int n_buckets)
{
    return n_buckets > 0 ? belt_length_m / n_buckets : 0;
}

#endif
