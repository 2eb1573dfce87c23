/* The PNG page of every plot (cpl/plot.h): a new PLplot stream on pngcairo into a temporary,
 * committed with the atomic-write helper when the page ends. */
#include <cpl/plot.h>
#include <cpl/status.h>

#include <stdio.h>

#include <plplot.h>

#include "atomic_file.h"

int cpl_plot_page_begin(cpl_plot_page *pg, const char *path, int w_px, int h_px, int nx, int ny,
                        char *msg, size_t msg_n)
{
    const int n = snprintf(pg->path, sizeof pg->path, "%s", path);
    if (n < 0 || (size_t)n >= sizeof pg->path ||
        atomic_file_tmp_name(pg->path, pg->tmp, sizeof pg->tmp)) {
        if (msg) snprintf(msg, msg_n, "%.200s...: plot path too long", path);
        return CPL_E_IO;
    }
    PLINT strm;
    plmkstrm(&strm);
    plsdev("pngcairo");
    plsfnam(pg->tmp);
    if (w_px > 0 && h_px > 0) plspage(0, 0, w_px, h_px, 0, 0);
    plscolbg(255, 255, 255);
    if (nx > 1 || ny > 1) plssub(nx, ny);
    plinit();
    plscol0(15, 0, 0, 0); /* colour 15 (white by default) as the black of axes and labels */
    plcol0(15);
    return CPL_OK;
}

int cpl_plot_page_end(cpl_plot_page *pg, char *msg, size_t msg_n)
{
    plend1();
    char m[1024];
    if (atomic_file_commit(pg->tmp, pg->path, m, sizeof m)) {
        remove(pg->tmp);
        if (msg) snprintf(msg, msg_n, "%s", m);
        return CPL_E_IO;
    }
    return CPL_OK;
}
