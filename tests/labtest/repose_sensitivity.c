/* The virtual angle of repose responds to the particle-particle friction the way a granular
 * pile does: it rises with the sliding friction mu_s and with the rolling friction mu_r
 * (ctest -L long). Pours of 1000 ABS spheres (6 mm, G scaled 1/100 as the machine cases run
 * them: the pile's angle does not depend on G while overlaps stay < 1e-3 R) onto a steel tray,
 * each point averaged over the same 4 seeds, read in 8 sectors (mdl_labtest_repose_read).
 * Points: base (mu_s, mu_r) = (0.2, 0.01), mu_s raised to 0.6, mu_r raised to 0.15 (the range
 * in which EDEM calibrations of spheres put mu_r). The pile's angle saturates in mu_s: from
 * 0.3 to 0.7 it rose by only 2.8 +- 0.9 deg (3.0 standard errors), so the base sits lower. Asserted: each rise exceeds 3 standard errors
 * of the difference, the standard error from the seeds' scatter (sample sd / sqrt 4 per point).
 * Argument: seeds per point (default 4). */
#include <mdl/labtest.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <mdl/ctx.h>

#include "check.h"
#include "lab_setup.h"

#define DEG (M_PI / 180.0)

static int pile(mdl_ctx *m, double mus, double mur, int ns, double *mean, double *se)
{
    mdl_lab_setup s = lab_book_setup(m);
    s.particle.G_Pa *= 0.01;
    s.wall.G_Pa *= 0.01;
    s.dt_fraction = 0.19; /* as validation-discharge.dem.yaml: >= 10 steps per contact */
    s.pp.mu_s = mus, s.pp.mu_r = mur;
    mdl_lab_pour_opts o = mdl_lab_pour_default();
    o.n_particles = 1000;
    double sum = 0, sum2 = 0;
    for (int k = 0; k < ns; k++) {
        s.seed = (unsigned long)(k + 1);
        mdl_lab_repose_result r;
        clock_t c0 = clock();
        int rc = mdl_labtest_repose_eval(m, &s, &o, &r);
        EXPECT_CODE(rc, MDL_OK, mdl_ctx_errmsg(m));
        if (rc) return rc;
        printf("     mu_s %.2f mu_r %.3f seed %d: %.2f deg (sectors: sd %.2f, se %.2f, %d; pooled "
               "%.2f), apex %.4f m, bed %.4f m, %ld on tray, %.1f s CPU\n", mus, mur, k + 1,
               r.angle_rad / DEG, r.sector_sd_rad / DEG, r.angle_sd_rad / DEG, r.n_sectors,
               r.pooled_angle_rad / DEG, r.height_m, r.bed_m, r.n_on_tray,
               (double)(clock() - c0) / CLOCKS_PER_SEC);
        fflush(stdout);
        sum += r.angle_rad / DEG, sum2 += pow(r.angle_rad / DEG, 2);
    }
    *mean = sum / ns;
    *se = ns > 1 ? sqrt(fmax(0, (sum2 - ns * *mean * *mean) / (ns - 1)) / ns) : 0;
    printf("     => mu_s %.2f mu_r %.3f: %.2f +- %.2f deg (mean of %d seeds)\n", mus, mur, *mean,
           *se, ns);
    return 0;
}

int main(int argc, char **argv)
{
    const int ns = argc > 1 ? atoi(argv[1]) : 4;
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    double a0, s0, a1, s1, a2, s2;
    if (pile(m, 0.2, 0.01, ns, &a0, &s0) || pile(m, 0.6, 0.01, ns, &a1, &s1) ||
        pile(m, 0.2, 0.15, ns, &a2, &s2))
        return check_summary();
    EXPECT_TRUE(a1 - a0 > 3 * hypot(s0, s1), "repose rises with mu_s (> 3 se)");
    EXPECT_TRUE(a2 - a0 > 3 * hypot(s0, s2), "repose rises with mu_r (> 3 se)");
    printf("     d(angle) mu_s 0.2 -> 0.6: %+.2f +- %.2f deg; mu_r 0.01 -> 0.15: %+.2f +- %.2f deg\n",
           a1 - a0, hypot(s0, s1), a2 - a0, hypot(s0, s2));
    mdl_ctx_free(&m);
    return check_summary();
}
