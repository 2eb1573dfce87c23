/* plot.h: line plots to PNG through PLplot (device pngcairo), for the elevsim subcommands. */
#ifndef ELEVSIM_CMD_PLOT_H
#define ELEVSIM_CMD_PLOT_H

#include <stddef.h>

/* One curve of a plot. */
typedef struct {
    const double *x, *y;
    size_t n;
    const char *label; /* legend text (NULL: none) */
    int style;         /* 0 line, 1 points, 2 line + points */
} plot_series;

/* Write a PNG at path with the series on common axes (autoscaled). Returns 0, or -1 when the
 * file cannot be written or there is nothing to plot (message in err). */
int plot_png(const char *path, const char *title, const char *xlabel, const char *ylabel,
             const plot_series *s, int ns, char *err, size_t errlen);

#endif
