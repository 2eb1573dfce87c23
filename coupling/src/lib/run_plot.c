/* The PNG plots of a coupled run (cpl/run.h): series channels against time (PLplot, pngcairo):
 * <prefix>_power.png, _torque.png (total and due to the material) and _deflection.png (largest
 * and at the feed height), each written to a temporary and put in place (common/atomic_file.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <plplot.h>

#include <cpl/plot.h>

#include "run_impl.h"

/* One plot of series column c1 (and c2 when >= 0) against time; CPL_E_IO when it cannot be put
 * in place (the message in run->err). */
static int plot(cpl_run *run, const char *path, const char *title, const char *ylab,
                 int c1, const char *l1, int c2, const char *l2)
{
    const size_t n = run->n;
    if (n < 2) return CPL_OK;
    PLFLT *x = malloc(n * sizeof *x), *y1 = malloc(n * sizeof *y1), *y2 = malloc(n * sizeof *y2);
    if (!x || !y1 || !y2) {
        free(x), free(y1), free(y2);
        return CPL_FAIL(&run->err, CPL_E_NOMEM, "%.1000s: out of memory", path);
    }
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        x[i] = run->ser[i][CPL_RUN_SER_TIME];
        y1[i] = run->ser[i][c1];
        y2[i] = c2 >= 0 ? run->ser[i][c2] : y1[i];
        lo = fmin(lo, fmin(y1[i], y2[i]));
        hi = fmax(hi, fmax(y1[i], y2[i]));
    }
    if (!(hi > lo)) hi = lo + 1;
    const double pad = 0.05 * (hi - lo);
    cpl_plot_page pg;
    char msg[sizeof run->err.msg];
    if (cpl_plot_page_begin(&pg, path, 0, 0, 1, 1, msg, sizeof msg)) {
        free(x), free(y1), free(y2);
        return CPL_FAIL(&run->err, CPL_E_IO, "%s", msg);
    }
    plenv(x[0], x[n - 1], lo - pad, hi + pad, 0, 0);
    pllab("time [s]", ylab, title);
    plcol0(1);
    plline((PLINT)n, x, y1);
    plptex(x[0] + 0.02 * (x[n - 1] - x[0]), hi - pad, 1, 0, 0, l1);
    if (c2 >= 0) {
        plcol0(9);
        plline((PLINT)n, x, y2);
        plptex(x[0] + 0.02 * (x[n - 1] - x[0]), hi - 2.5 * pad, 1, 0, 0, l2);
    }
    free(x), free(y1), free(y2);
    if (cpl_plot_page_end(&pg, msg, sizeof msg)) return CPL_FAIL(&run->err, CPL_E_IO, "%s", msg);
    return CPL_OK;
}

int cpl_run_plot(cpl_run *run)
{
    char path[2200];
    snprintf(path, sizeof path, "%s_power.png", run->prefix);
    int rc = plot(run, path, "electric input power", "P [W]", CPL_RUN_SER_POWER, "P", -1, NULL);
    snprintf(path, sizeof path, "%s_torque.png", run->prefix);
    if (!rc)
        rc = plot(run, path, "head-shaft torque", "T [N m]", CPL_RUN_SER_HEAD_TORQUE, "total",
                  CPL_RUN_SER_MATERIAL_TORQUE, "material");
    snprintf(path, sizeof path, "%s_deflection.png", run->prefix);
    if (!rc)
        rc = plot(run, path, "up-leg deflection", "w [m]", CPL_RUN_SER_DEFLECTION_MAX, "max",
                  CPL_RUN_SER_DEFLECTION_FEED, "at feed height");
    return rc;
}
