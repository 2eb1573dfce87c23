/* A branch (dem_io_restart_set_branch): a restart continued with the case's material values.
 * The reference is the analytic sliding of a sphere on a plane under gravity, not the restart
 * code: while the contact point slips, Coulomb friction mu N with the mean N = m g decelerates
 * the centre at mu g (and spins the sphere up at 5/2 mu g / R), whatever happened before. A
 * sphere launched at 0.5 m/s slides on mu = 0.3; its state at 10 ms is branched into a case with
 * mu = 0.5, where it must decelerate at 0.5 g over the next 10 ms (2 %; the normal contact's
 * bounce after the drop of 1 um makes N oscillate about m g). Also: the branch names what
 * changed; a plain read of the same file is refused; a branch into the same case continues
 * bit for bit; a stiffer case steps with its own, shorter dt (and still slides at mu g);
 * density and contact law cannot change in a branch (refused, naming the item). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <dem/dem.h>
#include <dem/io.h>

#include "check.h"

static const double R = 1e-3, V0 = 0.5, G = 9.81;

static dem_ctx *make(double mu, double stiffen, double rho, int branch)
{
    dem_ctx *ctx = NULL;
    dem_ctx_create(&ctx);
    const double g[3] = {0, 0, -G};
    dem_ctx_set_gravity(ctx, g);
    dem_ctx_set_dt_fraction(ctx, 0.2);
    dem_ctx_set_max_impact_speed(ctx, 0.5);
    dem_material grain = {.name = "grain", .density_kg_m3 = rho, .E_Pa = 1e7 * stiffen, .nu = 0.3};
    /* the plane 1e6 stiffer and denser: rigid, and the sphere's Rayleigh step sets dt */
    dem_material wall = {.name = "rigid", .density_kg_m3 = 2.5e9, .E_Pa = 1e13, .nu = 0.3};
    int a = -1, b = -1, part = -1;
    dem_material_add(ctx, &grain, &a);
    dem_material_add(ctx, &wall, &b);
    dem_pair p = dem_pair_default();
    p.restitution = 0.5;
    p.mu_s = mu;
    if (dem_pair_set(ctx, a, b, &p) || dem_pair_set(ctx, a, a, &p))
        printf("pair: %s\n", dem_ctx_errmsg(ctx));
    const double p0[3] = {0, 0, 0}, n0[3] = {0, 0, 1};
    if (dem_part_create_plane(ctx, p0, n0, b, &part)) printf("plane: %s\n", dem_ctx_errmsg(ctx));
    dem_particle s = {.x_m = {0, 0, R + 1e-6}, .v_m_s = {V0, 0, 0}, .radius_m = R, .material = a};
    int64_t id;
    dem_particle_add(ctx, &s, 1, &id);
    if (dem_ctx_init(ctx)) printf("init: %s\n", dem_ctx_errmsg(ctx));
    if (branch) dem_io_restart_set_branch(ctx, 1);
    return ctx;
}

static dem_particle get(const dem_ctx *ctx)
{
    dem_particle p;
    dem_particle_get(ctx, 1, &p);
    return p;
}

/* Step ctx by about `span` seconds; the centre's mean deceleration over them [m/s^2]. */
static double decel(dem_ctx *ctx, double span)
{
    const double t0 = dem_ctx_get_time(ctx), v0 = get(ctx).v_m_s[0];
    dem_ctx_step(ctx, (long)ceil(span / dem_ctx_get_dt(ctx)));
    const dem_particle q = get(ctx);
    EXPECT_TRUE(q.v_m_s[0] - q.w_rad_s[1] * R > 0.01, "the contact point still slips");
    return (v0 - q.v_m_s[0]) / (dem_ctx_get_time(ctx) - t0);
}

int main(void)
{
    const char *path = "restart_branch_test.h5";
    dem_ctx *a = make(0.3, 1, 2500, 0);
    EXPECT_REL(decel(a, 0.01), 0.3 * G, 0.02, "mu 0.3: the sphere slides at 0.3 g");
    EXPECT_CODE(dem_io_restart_write(a, path), DEM_OK, "its state at 10 ms written");

    dem_ctx *plain = make(0.5, 1, 2500, 0);
    EXPECT_CODE(dem_io_restart_read(plain, path), DEM_E_INPUT, "a plain read into mu 0.5 refused");
    EXPECT_HAS(dem_ctx_errmsg(plain), "mu_s = 0.29999999999999999 in the restart, 0.5 in the case",
               "names the value that differs");
    dem_ctx_free(&plain);

    dem_ctx *b = make(0.5, 1, 2500, 1);
    EXPECT_CODE(dem_io_restart_read(b, path), DEM_OK, "a branch into mu 0.5 reads");
    printf("changes: %s\n", dem_io_restart_changes(b));
    EXPECT_TRUE(!strcmp(dem_io_restart_changes(b), "interaction 'grain'-'grain': mu_s = "
                        "0.29999999999999999 in the restart, 0.5 in the case; interaction "
                        "'grain'-'rigid': mu_s = 0.29999999999999999 in the restart, 0.5 in the "
                        "case"), "the branch lists the two frictions it changed, once each");
    EXPECT_TRUE(dem_ctx_get_time(b) == dem_ctx_get_time(a), "it goes on from the file's time");
    EXPECT_REL(decel(b, 0.01), 0.5 * G, 0.02, "branched to mu 0.5: it slides at 0.5 g");

    dem_ctx *same = make(0.3, 1, 2500, 1);
    EXPECT_CODE(dem_io_restart_read(same, path), DEM_OK, "a branch into the same case reads");
    EXPECT_TRUE(!strcmp(dem_io_restart_changes(same), ""), "and lists no change");
    decel(same, 0.01);
    decel(a, 0.01);
    const dem_particle pa = get(a), ps = get(same);
    int same_bits = 1;
    for (int k = 0; k < 3; k++)
        same_bits &= pa.x_m[k] == ps.x_m[k] && pa.v_m_s[k] == ps.v_m_s[k] &&
                     pa.w_rad_s[k] == ps.w_rad_s[k];
    EXPECT_TRUE(same_bits, "and continues bit for bit as the run itself");
    dem_ctx_free(&same);

    dem_ctx *stiff = make(0.5, 4, 2500, 1);
    const double dt4 = dem_ctx_get_dt(stiff);
    EXPECT_CODE(dem_io_restart_read(stiff, path), DEM_OK, "a branch into E x 4 reads");
    printf("changes: %s\n", dem_io_restart_changes(stiff));
    EXPECT_HAS(dem_io_restart_changes(stiff), "dt_s = ", "lists the step it changed");
    EXPECT_HAS(dem_io_restart_changes(stiff), "material 'grain': G_Pa = ", "and the modulus");
    EXPECT_TRUE(dem_ctx_get_dt(stiff) == dt4 && fabs(dt4 / dem_ctx_get_dt(b) - 0.5) < 1e-12,
                "and steps with the case's dt (half: the Rayleigh step goes as 1/sqrt(G))");
    EXPECT_REL(decel(stiff, 0.01), 0.5 * G, 0.02, "E x 4, mu 0.5: it slides at 0.5 g");
    dem_ctx_free(&stiff);

    dem_ctx *dense = make(0.5, 1, 3000, 1);
    EXPECT_CODE(dem_io_restart_read(dense, path), DEM_E_INPUT, "a branch cannot change density");
    EXPECT_HAS(dem_ctx_errmsg(dense), "density_kg_m3 = 2500 in the restart, 3000 in the case: a "
               "branch cannot change it", "names the density and why");
    dem_ctx_free(&dense);

    EXPECT_CODE(dem_io_restart_set_branch(b, 2), DEM_E_INPUT, "branch takes 0 or 1");
    dem_ctx_free(&a);
    dem_ctx_free(&b);
    unlink(path);
    return check_summary();
}
