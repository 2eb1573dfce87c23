/* PNG plots of the filling observer (cpl/filling.h) with PLplot: per bucket the force along the
 * running direction vs time with each pass's mean drag F_hs drawn over its zone window, and the
 * filling factor of every pass. Written to a temporary name and renamed. */
#include <cpl/filling.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <plplot.h>

#include <cpl/plot.h>
#include "filling_impl.h"

static int frame(cpl_filling *f, cpl_plot_page *pg, const char *path, double x0, double x1,
                 double y0, double y1, const char *xl, const char *yl, const char *title)
{
    char m[600];
    if (cpl_plot_page_begin(pg, path, 0, 0, 1, 1, m, sizeof m))
        return CPL_FAIL(&f->err, CPL_E_IO, "%s", m);
    plenv(x0, x1, y0, y1, 0, 0);
    pllab(xl, yl, title);
    return CPL_OK;
}

static int finish(cpl_filling *f, cpl_plot_page *pg)
{
    char m[600];
    if (cpl_plot_page_end(pg, m, sizeof m)) return CPL_FAIL(&f->err, CPL_E_IO, "%s", m);
    return CPL_OK;
}

int cpl_filling_plot(cpl_filling *f, const char *prefix)
{
    char path[4096], title[128];
    cpl_plot_page pg;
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
        snprintf(title, sizeof title, "bucket %d: particles' force along the running direction",
                 k);
        if ((rc = frame(f, &pg, path, x[0], x[f->nobs - 1], lo - pad, hi + pad, "time [s]",
                        "F [N]", title)))
            break;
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
        rc = finish(f, &pg);
    }
    if (!rc && f->npass > 0) {
        double hi = 0, t1 = f->ts[f->nobs - 1];
        for (size_t i = 0; i < f->npass; i++) hi = fmax(hi, f->pass[i].k_phi);
        if (!(hi > 0)) hi = 1;
        snprintf(path, sizeof path, "%s_fill_kphi.png", prefix);
        rc = frame(f, &pg, path, f->t_first, t1, 0, 1.1 * hi, "time leaving the zone [s]",
                   "k_phi [-]", "filling factor per bucket pass");
        if (!rc) plcol0(1);
        for (size_t i = 0; !rc && i < f->npass; i++) {
            PLFLT px = f->pass[i].t_out_s, py = f->pass[i].k_phi;
            plpoin(1, &px, &py, 17);
        }
        if (!rc) rc = finish(f, &pg);
    }
    free(x), free(y);
    return rc;
}
