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

/* Start a PNG page of w x h pixels written to file (device pngcairo) on a new PLplot stream:
 * white background, colour 15 as the black of axes and labels, selected. The caller draws and
 * ends the stream with plend1(). */
void plot_page_open(const char *file, int w_px, int h_px);
/* Write a PNG at path with the series on common axes (autoscaled). Returns 0, or -1 when the
 * file cannot be written or there is nothing to plot (message in err). */
int plot_png(const char *path, const char *title, const char *xlabel, const char *ylabel,
             const plot_series *s, int ns, char *err, size_t errlen);

#endif
