/* Per-thread, per-phase wall-clock timers of the step: a bench-only build flag.
 * Configure with -DELEVSIM_PHASE_TIMERS=ON; the default build compiles every macro to nothing.
 * The sums live in dem_tbuf (dem_impl.h) and are printed to stderr every DEM_PH_EVERY calls of
 * the pair forces. Load-independent evidence for the 2-thread scaling: time in each phase and
 * time waiting at each barrier and region end, per thread (bench/README.md). */
#ifndef DEM_PHASE_TIMERS_H
#define DEM_PHASE_TIMERS_H

enum {
    DEM_PH_FORK,    /* pair region: master's entry -> this thread's first instruction */
    DEM_PH_ZERO,    /* zeroing own forces and the spill range */
    DEM_PH_PAIR,    /* pair_block */
    DEM_PH_WALL,    /* part contacts of the block */
    DEM_PH_BAR,     /* waiting at the barrier */
    DEM_PH_POST,    /* spill sums (t > 0) or part-load pass (t = 0) */
    DEM_PH_END,     /* waiting at the region's end */
    DEM_PH_KICK,    /* kick_block */
    DEM_PH_KEND,    /* waiting at the kick region's end (incl. fork) */
    DEM_PH_FWALL,   /* wall time of dem_forces_pairs (thread 0 row) */
    DEM_PH_GAP_A,   /* dem_forces_pairs end -> kick start (dem_parts_forces, serial) */
    DEM_PH_GAP_B,   /* kick end -> dem_forces_pairs start (list check/rebuild, serial) */
    DEM_PH_N
};
#define DEM_PH_MAXT 8
#define DEM_PH_EVERY 2000

#ifdef DEM_PHASE_TIMERS
#include <stdio.h>
#include <time.h>
static inline double dem_ph_now(void)
{
    struct timespec ts;
    #ifdef DEM_PHASE_CPU /* this thread's CPU time: shows preemption (wall - cpu) */
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
#else
    clock_gettime(CLOCK_MONOTONIC, &ts);
#endif
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
#define DEM_PH_DECL(v) double v = dem_ph_now()
#define DEM_PH_ADD(tb, t, which, t0)                                                            \
    do {                                                                                       \
        double ph_now_ = dem_ph_now();                                                         \
        if ((t) < DEM_PH_MAXT) (tb)->ph[t][which] += ph_now_ - (t0);                              \
        (t0) = ph_now_;                                                                        \
    } while (0)
#define DEM_PH_SET(var, val) ((var) = (val))
static inline void dem_ph_print(const double ph[][DEM_PH_N], int nt, long calls)
{
    static const char *name[DEM_PH_N] = {"fork", "zero", "pair", "wall", "barrier", "post",
                                         "end", "kick", "kick_end", "forces_wall", "gap_parts",
                                         "gap_list"};
    fprintf(stderr, "PHASES calls=%ld [ms/step]\n", calls);
    for (int p = 0; p < DEM_PH_N; p++) {
        fprintf(stderr, "  %-12s", name[p]);
        for (int t = 0; t < nt && t < DEM_PH_MAXT; t++)
            fprintf(stderr, " %8.4f", 1e3 * ph[t][p] / (double)calls);
        fprintf(stderr, "\n");
    }
}
#else
#define DEM_PH_DECL(v) ((void)0)
#define DEM_PH_ADD(tb, t, which, t0) ((void)0)
#define DEM_PH_SET(var, val) ((void)0)
#endif
#endif
