/* Line plots to PNG on a cpl/plot.h page (its own PLplot stream, so that plots do not leak
 * settings into each other, put in place when complete). */
#include "plot.h"

#include <math.h>
#include <stdio.h>

#include <plplot/plplot.h>

#include <cpl/plot.h>

int plot_png(const char *path, const char *title, const char *xlabel, const char *ylabel,
             const plot_series *s, int ns, char *err, size_t errlen)
{
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (int k = 0; k < ns; k++)
        for (size_t i = 0; i < s[k].n; i++) {
            if (!isfinite(s[k].x[i]) || !isfinite(s[k].y[i])) continue;
            x0 = fmin(x0, s[k].x[i]);
            x1 = fmax(x1, s[k].x[i]);
            y0 = fmin(y0, s[k].y[i]);
            y1 = fmax(y1, s[k].y[i]);
        }
    if (!(x1 >= x0) || !(y1 >= y0)) {
        snprintf(err, errlen, "%s: nothing to plot", path);
        return -1;
    }
    if (x1 == x0) x1 = x0 + 1;
    double dy = y1 - y0;
    if (dy <= 0) dy = fabs(y0) > 0 ? 0.1 * fabs(y0) : 1;
    y0 -= 0.05 * dy;
    y1 += 0.05 * dy;
    cpl_plot_page pg;
    if (cpl_plot_page_begin(&pg, path, 1000, 700, 1, 1, err, errlen)) return -1;
    plenv(x0, x1, y0, y1, 0, 2);
    pllab(xlabel, ylabel, title);
    static const int cols[] = {1, 9, 3, 8, 12, 13};
    for (int k = 0; k < ns; k++) {
        plcol0(cols[k % 6]);
        if (s[k].style != 1) plline((PLINT)s[k].n, s[k].x, s[k].y);
        if (s[k].style >= 1) plpoin((PLINT)s[k].n, s[k].x, s[k].y, 17);
        if (s[k].label) {
            plptex(x0 + 0.02 * (x1 - x0), y1 - (0.06 + 0.05 * k) * (y1 - y0), 1, 0, 0, s[k].label);
        }
    }
    return cpl_plot_page_end(&pg, err, errlen) ? -1 : 0;
}
