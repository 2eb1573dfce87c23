/* The sparse Jacobian's workspace (jac.c) fits every belt size: for N = 18 (the least the
 * validation elevator's 18 buckets allow; the reader's minimum is 8), 19, 20, 30, 40, 50, 60, 80
 * belt nodes and 2 (the reader's minimum), 3 and 24 (default) span points, with the quasi-static
 * motor and, at N = 40, the dq motor (5 more dense columns), a KLU start-up (0 -> 50 Hz over
 * 0.1 s) runs and the pattern's entry count equals its allocation, computed in closed form
 * (drive_get_solver_stats: jac_nnz == jac_capacity). Written for AddressSanitizer (the ASan
 * suite of .ci/test.sh): a heap-buffer-overflow in drive_jac_linsys was reported at N = 40..80
 * (the span columns were sized 8M instead of 16M - 8, which overran for N < 4M - 4). */
#include "drive_test.h"
#include "check.h"

#include <math.h>

int main(void)
{
    static const int Ns[] = {18, 19, 20, 30, 40, 50, 60, 80};
    static const int Ms[] = {2, 3, 24};
    for (size_t a = 0; a < sizeof Ns / sizeof *Ns; a++)
        for (size_t b = 0; b < sizeof Ms / sizeof *Ms; b++) {
            drive_params p = dt_machine();
            p.linsol = DRIVE_LS_KLU;
            p.n_nodes = Ns[a];
            p.n_span_points = Ms[b];
            if (Ns[a] == 40) p.motor_model = DRIVE_MOTOR_DQ;
            drive_ctx *c = NULL;
            char what[128];
            snprintf(what, sizeof what, "N = %d, M = %d: create + init + advance 0.1 s", Ns[a], Ms[b]);
            int rc = drive_ctx_create(&p, &c);
            if (!rc) rc = drive_ctx_init(c);
            double ts[] = {0, 0.1}, fs[] = {0, 50};
            if (!rc) rc = drive_set_schedule(c, 2, ts, fs);
            if (!rc) rc = drive_advance_to(c, 0.1);
            if (rc) printf("%s\n", c ? drive_ctx_errmsg(c) : "out of memory");
            EXPECT_TRUE(rc == 0, what);
            if (!rc) {
                drive_solver_stats st;
                drive_get_solver_stats(c, &st);
                printf("N = %d, M = %d: %ld entries, capacity %ld\n", Ns[a], Ms[b], st.jac_nnz, st.jac_capacity);
                snprintf(what, sizeof what, "N = %d, M = %d: pattern entries = capacity", Ns[a], Ms[b]);
                EXPECT_TRUE(st.jac_nnz > 0 && st.jac_nnz == st.jac_capacity, what);
            }
            drive_ctx_free(&c);
        }
    return check_summary();
}
