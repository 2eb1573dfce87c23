/* cpl/plot.h: the one PNG page set-up of elevsim's plots (PLplot, device pngcairo), used by the
 * coupling library's plots and by the commands'. A page draws into a temporary beside its path
 * and is put in place atomically when it ends, so a reader (or a crash) never sees half a PNG.
 *
 *   cpl_plot_page pg;
 *   if (cpl_plot_page_begin(&pg, "out/x.png", 1000, 700, 1, 1, msg, n)) return error;
 *   plenv(...); plline(...);            // PLplot calls on the page's stream
 *   if (cpl_plot_page_end(&pg, msg, n)) return error;
 *
 * Not thread-safe (PLplot keeps a current stream). */
#ifndef ELEVSIM_CPL_PLOT_H
#define ELEVSIM_CPL_PLOT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    char path[4096]; /* where the PNG goes */
    char tmp[4200];  /* what PLplot writes: "<path>.tmp" */
} cpl_plot_page;

/* Begin a PNG page of w_px x h_px pixels (0: PLplot's default size) with nx x ny sub-pages on a
 * new PLplot stream: white background, colour 15 the black of axes and labels, selected.
 * CPL_OK, or CPL_E_IO when the path is too long (message in msg; msg may be NULL). */
int cpl_plot_page_begin(cpl_plot_page *pg, const char *path, int w_px, int h_px, int nx, int ny,
                        char *msg, size_t msg_n);
/* End the page's stream and put the PNG in place of pg->path. CPL_OK, or CPL_E_IO naming the
 * path (the temporary removed). */
int cpl_plot_page_end(cpl_plot_page *pg, char *msg, size_t msg_n);

#ifdef __cplusplus
}
#endif

#endif
