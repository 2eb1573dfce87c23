/* Checkpoint and resume of the coupled run (cpl/checkpoint.h): 60 ABS spheres in a bucket of
 * the validation elevator at 40 Hz, exchange every 4 DEM steps. Run A writes a checkpoint at
 * 0.10 s and goes on to 0.20 s; run B is a new sim of the same case that reads the checkpoint
 * and runs to 0.20 s. Every particle array, the drive's whole state and every audit term must
 * be equal with == (bit identity on one thread is the claim). B's energy audit over the whole
 * run (from A's start) must close within 2 % of the electric input, as an uninterrupted run's
 * does (tests/coupling/energy_audit.c): the counters carried over are the run's own. The
 * caller's block comes back as written. Refusals: a case with another exchange interval
 * (names the key and both values), a truncated file, a DEM restart without /coupled. No
 * `.part` file is left behind. */
#include "check.h"
#include "cpl_fixture.h"

#include <cpl/checkpoint.h>
#include <dem/diag.h>
#include <drive/state.h>

#include <stdio.h>
#include <unistd.h>

static const char *CK = "checkpoint_resume.h5";

typedef struct {
    size_t n, nd;
    double *a; /* 10 per particle: x y z vx vy vz wx wy wz r */
    double *drive;
    cpl_energy e;
} snap;

static void grab(cpl_sim *sim, snap *s)
{
    dem_particle_view v;
    dem_particle_get_view(cpl_sim_get_dem(sim), &v);
    s->n = v.n;
    s->a = malloc(10 * v.n * sizeof *s->a + 1);
    const double *src[10] = {v.x, v.y, v.z, v.vx, v.vy, v.vz, v.wx, v.wy, v.wz, v.r};
    for (int q = 0; q < 10; q++) memcpy(s->a + q * v.n, src[q], v.n * sizeof *s->a);
    drive_ctx *d = cpl_sim_get_drive(sim);
    drive_state_size(d, &s->nd);
    s->drive = malloc(s->nd * sizeof *s->drive);
    drive_state_get(d, s->drive, s->nd);
    cpl_sim_get_energy(sim, &s->e);
}

static fix_opts opts(void)
{
    fix_opts o = fix_defaults();
    o.exchange_every = 4;
    return o;
}

int main(void)
{
    fix_opts o = opts();
    cpl_sim *A, *B;
    if (fix_sim(&o, &A) || fix_sim(&o, &B)) return 1;
    const char blk[] = "series rows 0..41";
    EXPECT_CODE(cpl_sim_advance_to(A, 0.10), CPL_OK, "run A to 0.10 s");
    const double tc = cpl_sim_get_time(A);
    EXPECT_CODE(cpl_sim_checkpoint_write(A, CK, blk, sizeof blk), CPL_OK, "checkpoint written");
    EXPECT_TRUE(access("checkpoint_resume.h5.part", F_OK) != 0, "no .part file left");
    EXPECT_CODE(cpl_sim_advance_to(A, 0.20), CPL_OK, "run A on to 0.20 s");
    void *u = NULL;
    size_t un = 0;
    int rc = cpl_sim_checkpoint_read(B, CK, &u, &un);
    EXPECT_CODE(rc, CPL_OK, "run B resumes from the checkpoint");
    if (rc) printf("%s\n", cpl_sim_errmsg(B));
    EXPECT_TRUE(un == sizeof blk && u && !memcmp(u, blk, un), "caller's block returned");
    free(u);
    EXPECT_TRUE(cpl_sim_get_time(B) == tc, "resumed at the checkpoint's time [s]");
    EXPECT_CODE(cpl_sim_advance_to(B, 0.20), CPL_OK, "run B to 0.20 s");
    snap a, b;
    grab(A, &a);
    grab(B, &b);
    printf("particles %zu / %zu; drive state %zu doubles; electric in %.17g / %.17g J\n", a.n,
           b.n, a.nd, a.e.electric_in_J, b.e.electric_in_J);
    EXPECT_TRUE(a.n == b.n && a.n > 0 && !memcmp(a.a, b.a, 10 * a.n * sizeof *a.a),
                "particles bit-identical");
    EXPECT_TRUE(a.nd == b.nd && !memcmp(a.drive, b.drive, a.nd * sizeof *a.drive),
                "drive state bit-identical");
    EXPECT_TRUE(!memcmp(&a.e, &b.e, sizeof a.e), "energy audit bit-identical");
    dem_diag_contacts ca, cb;
    dem_diag_get_contacts(cpl_sim_get_dem(A), &ca);
    dem_diag_get_contacts(cpl_sim_get_dem(B), &cb);
    printf("deepest sphere-part overlap %.6g R / %.6g R at t = %.6g / %.6g s\n", ca.part_overlap_R,
           cb.part_overlap_R, ca.part_t_s, cb.part_t_s);
    EXPECT_TRUE(ca.part_overlap_R > 0 && !memcmp(&ca, &cb, sizeof ca),
                "the diagnostics' record (deepest contacts) carried over");
    printf("resumed audit: in %.6g J, bucket work %.6g J, residual %.4g J (%.3g)\n",
           b.e.electric_in_J, b.e.bucket_work_J, b.e.residual_J, b.e.relative);
    EXPECT_TRUE(b.e.bucket_work_J > 0.01, "the buckets did work on the particles");
    EXPECT_ABS(b.e.relative, 0, 0.02, "resumed run's audit residual / electric input");
    /* refusals */
    cpl_sim *C;
    fix_opts o2 = opts();
    o2.exchange_every = 2;
    if (fix_sim(&o2, &C)) return 1;
    EXPECT_CODE(cpl_sim_checkpoint_read(C, CK, NULL, NULL), CPL_E_INPUT, "another exchange interval refused");
    EXPECT_HAS(cpl_sim_errmsg(C), "exchange_every = 4", "the message names the key and the value");
    printf("refusal: %s\n", cpl_sim_errmsg(C));
    cpl_sim_free(&C);
    FILE *f = fopen(CK, "r+b");
    if (f) {
        fseek(f, 0, SEEK_END);
        const long len = ftell(f);
        fclose(f);
        EXPECT_TRUE(truncate(CK, len / 3) == 0, "truncate");
    }
    if (fix_sim(&o, &C)) return 1;
    EXPECT_CODE(cpl_sim_checkpoint_read(C, CK, NULL, NULL), CPL_E_IO, "truncated checkpoint refused");
    printf("refusal: %s\n", cpl_sim_errmsg(C));
    EXPECT_TRUE(dem_io_restart_write(cpl_sim_get_dem(C), CK) == DEM_OK, "a DEM restart alone");
    EXPECT_CODE(cpl_sim_checkpoint_read(C, CK, NULL, NULL), CPL_E_INPUT, "a DEM restart is not a checkpoint");
    printf("refusal: %s\n", cpl_sim_errmsg(C));
    cpl_sim_free(&C);
    remove(CK);
    cpl_sim_free(&A);
    cpl_sim_free(&B);
    free(a.a), free(b.a), free(a.drive), free(b.drive);
    return check_summary();
}
