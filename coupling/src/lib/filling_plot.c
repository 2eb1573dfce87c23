/* PNG plots of the filling observer (cpl/filling.h) with PLplot: per bucket the force along the
 * running direction vs time with each pass's mean drag F_hs drawn over its zone window, and the
 * filling factor of every pass. Written to a temporary name and renamed. */
#include <cpl/filling.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <plplot.h>

#include "atomic_file.h"
#include "filling_impl.h"

static void frame(const char *path, double x0, double x1, double y0, double y1, const char *xl,
                  const char *yl, const char *title)
{
    plsdev("pngcairo");
    plsfnam(path);
    plscolbg(255, 255, 255);
    plinit();
    plscol0(15, 0, 0, 0); /* colour 15 (white by default) as the black of axes and labels */
    plcol0(15);
    plenv(x0, x1, y0, y1, 0, 0);
    pllab(xl, yl, title);
}

static int finish(cpl_filling *f, const char *tmp, const char *path)
{
    plend1();
    if (atomic_file_commit(tmp, path, NULL, 0)) {
        remove(tmp);
        return CPL_FAIL(&f->err, CPL_E_IO, "%.1000s: cannot write", path);
    }
    return CPL_OK;
}

int cpl_filling_plot(cpl_filling *f, const char *prefix)
{
    char path[4096], tmp[4200], title[128];
    if (f->nobs < 2) return CPL_OK;
    PLFLT *x = malloc(f->nobs * sizeof *x), *y = malloc(f->nobs * sizeof *y);
    if (!x || !y) {
        free(x), free(y);
        return CPL_FAIL(&f->err, CPL_E_NOMEM, "plots: out of memory");
    }
    int rc = CPL_OK;
    for (int k = 0; k < f->nb && !rc; k++) {
        int any = 0;
        for (size_t i = 0; i < f->npass; i++) any |= f->pass[i].bucket == k;
        if (!any) continue;
        const bucket_obs *b = &f->b[k];
        double lo = 0, hi = 0;
        for (size_t w = 0; w < f->nobs; w++) {
            x[w] = f->ts[w], y[w] = b->F[w];
            lo = fmin(lo, y[w]), hi = fmax(hi, y[w]);
        }
        if (!(hi > lo)) hi = lo + 1;
        const double pad = 0.05 * (hi - lo);
        snprintf(path, sizeof path, "%s_fill_force_b%02d.png", prefix, k);
        snprintf(tmp, sizeof tmp, "%s.tmp", path);
        snprintf(title, sizeof title, "bucket %d: particles' force along the running direction",
                 k);
        frame(tmp, x[0], x[f->nobs - 1], lo - pad, hi + pad, "time [s]", "F [N]", title);
        plcol0(1);
        plline((PLINT)f->nobs, x, y);
        plcol0(9); /* each pass: its mean drag F_hs = A / s over its window (eq 4.16) */
        for (size_t i = 0; i < f->npass; i++) {
            const cpl_filling_pass *p = &f->pass[i];
            if (p->bucket != k) continue;
            PLFLT px[2] = {p->t_in_s, p->t_out_s}, py[2] = {p->force_mean_N, p->force_mean_N};
            plwidth(3);
            plline(2, px, py);
            plwidth(1);
        }
        plcol0(15);
        plptex(x[0] + 0.02 * (x[f->nobs - 1] - x[0]), hi - pad, 1, 0, 0,
               "force (1 ms means); thick: F_hs = A/s per pass");
        rc = finish(f, tmp, path);
    }
    if (!rc && f->npass > 0) {
        double hi = 0, t1 = f->ts[f->nobs - 1];
        for (size_t i = 0; i < f->npass; i++) hi = fmax(hi, f->pass[i].k_phi);
        if (!(hi > 0)) hi = 1;
        snprintf(path, sizeof path, "%s_fill_kphi.png", prefix);
        snprintf(tmp, sizeof tmp, "%s.tmp", path);
        frame(tmp, f->t_first, t1, 0, 1.1 * hi, "time leaving the zone [s]", "k_phi [-]",
              "filling factor per bucket pass");
        plcol0(1);
        for (size_t i = 0; i < f->npass; i++) {
            PLFLT px = f->pass[i].t_out_s, py = f->pass[i].k_phi;
            plpoin(1, &px, &py, 17);
        }
        rc = finish(f, tmp, path);
    }
    free(x), free(y);
    return rc;
}
