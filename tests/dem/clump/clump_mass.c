/* Mass properties of clumps (dem_clump_type_add) against independent calculations:
 *  - one sphere and cube8 with non-overlapping members (separated, and just touching): the
 *    union is the sum of the spheres, so V = n 4/3 pi r^3 and I = sum (2/5 m r^2 + m d^2)
 *    (parallel axes) exactly;
 *  - two overlapping spheres: the union's volume by the lens formula (V = 2 V_s - V_lens,
 *    V_lens = pi (4r + d)(2r - d)^2 / 12) and the moment about the line of centres by the
 *    analytic integral of the union (a solid of revolution);
 *  - cube8 with overlapping members and the grit presets: a Monte Carlo integration written
 *    here (4e6 points, fixed seed) with its own standard error.
 * Tolerance: the library's own error estimate (dem_clump_props.rel_error), which must itself be
 * <= 1e-3 at the default grid, plus 4 standard errors of the Monte Carlo reference. The grid
 * estimate must also hold: |grid - exact| <= rel_error where the exact value is known. */
#include <dem/dem.h>
#include <dem/clump.h>

#include <math.h>
#include <stdio.h>

#include <gsl/gsl_rng.h>

#include "check.h"

static dem_ctx *ctx_with_material(double rho)
{
    dem_ctx *ctx;
    dem_ctx_create(&ctx);
    dem_material m = {.name = "grain", .density_kg_m3 = rho, .G_Pa = 1e9, .nu = 0.3};
    int id;
    dem_material_add(ctx, &m, &id);
    return ctx;
}

static int add_type(dem_ctx *ctx, const char *name, size_t n, double (*o)[3], const double *r,
                    dem_clump_props *pr)
{
    dem_clump_template t = {.name = name, .n = n, .offset_m = (const double(*)[3])o,
                            .radius_m = r, .material = 0};
    int type = -1;
    int rc = dem_clump_type_add(ctx, &t, &type);
    EXPECT_CODE(rc, DEM_OK, name);
    dem_clump_type_get_props(ctx, type, pr);
    return type;
}

/* Monte Carlo: volume and inertia tensor about the centre of mass (per unit density) of the
 * union, with the standard error of the volume. */
static void monte_carlo(size_t n, double (*o)[3], const double *r, long N, double *V,
                        double *sV, double I[3][3])
{
    double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
    for (size_t k = 0; k < n; k++)
        for (int a = 0; a < 3; a++) {
            lo[a] = fmin(lo[a], o[k][a] - r[k]);
            hi[a] = fmax(hi[a], o[k][a] + r[k]);
        }
    const double box = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 12345);
    long in = 0;
    double S[3] = {0, 0, 0}, C[3][3] = {{0}};
    for (long p = 0; p < N; p++) {
        double x[3];
        for (int a = 0; a < 3; a++) x[a] = lo[a] + (hi[a] - lo[a]) * gsl_rng_uniform(g);
        int hit = 0;
        for (size_t k = 0; k < n && !hit; k++) {
            const double dx = x[0] - o[k][0], dy = x[1] - o[k][1], dz = x[2] - o[k][2];
            hit = dx * dx + dy * dy + dz * dz < r[k] * r[k];
        }
        if (!hit) continue;
        in++;
        for (int a = 0; a < 3; a++) {
            S[a] += x[a];
            for (int b = 0; b < 3; b++) C[a][b] += x[a] * x[b];
        }
    }
    gsl_rng_free(g);
    const double f = (double)in / (double)N;
    *V = box * f;
    *sV = box * sqrt(f * (1 - f) / (double)N);
    double com[3];
    for (int a = 0; a < 3; a++) com[a] = S[a] / (double)in;
    double Cc[3][3];
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) Cc[a][b] = (C[a][b] / (double)in - com[a] * com[b]) * *V;
    const double tr = Cc[0][0] + Cc[1][1] + Cc[2][2];
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) I[a][b] = (a == b ? tr : 0) - Cc[a][b];
}

int main(void)
{
    const double rho = 2500.0;
    dem_ctx *ctx = ctx_with_material(rho);
    dem_clump_props p;
    char what[160];

    /* one sphere */
    {
        double o[1][3] = {{0.001, -0.002, 0.003}}, r[1] = {0.004};
        add_type(ctx, "sphere", 1, o, r, &p);
        const double V = 4.0 / 3.0 * M_PI * r[0] * r[0] * r[0], I = 0.4 * rho * V * r[0] * r[0];
        printf("sphere: grid error estimate %.3g\n", p.rel_error);
        EXPECT_TRUE(p.rel_error <= 1e-3, "sphere: error estimate <= 1e-3 at the default grid");
        EXPECT_REL(p.volume_m3, V, p.rel_error, "sphere volume within the error estimate");
        for (int k = 0; k < 3; k++) EXPECT_REL(p.inertia_kg_m2[k], I, p.rel_error, "sphere I_k");
        EXPECT_ABS(p.com_m[0], 0.001, 1e-9, "sphere centre of mass x");
    }
    /* cube8, non-overlapping: separated (r = a/5) and touching (r = a/4) */
    const double a = 0.01;
    const double radii[2] = {0.2 * a, 0.25 * a};
    for (int c = 0; c < 2; c++) {
        double o[8][3], r[8];
        size_t n;
        EXPECT_CODE(dem_clump_preset("cube8", a, radii[c], o, r, 8, &n), DEM_OK, "cube8 preset");
        snprintf(what, sizeof what, "cube8_%d", c);
        add_type(ctx, what, n, o, r, &p);
        const double rr = radii[c], h = 0.5 * a - rr;
        const double m = rho * 4.0 / 3.0 * M_PI * rr * rr * rr;
        const double V = 8 * 4.0 / 3.0 * M_PI * rr * rr * rr;
        const double I = 8 * (0.4 * m * rr * rr + m * 2 * h * h);
        printf("cube8 r = %g a: error estimate %.3g\n", rr / a, p.rel_error);
        EXPECT_TRUE(p.rel_error <= 1e-3, "cube8: error estimate <= 1e-3");
        snprintf(what, sizeof what, "cube8 r = %.2f a (no overlap): volume = 8 spheres", rr / a);
        EXPECT_REL(p.volume_m3, V, p.rel_error, what);
        snprintf(what, sizeof what, "cube8 r = %.2f a: mass", rr / a);
        EXPECT_REL(p.mass_kg, rho * V, p.rel_error, what);
        for (int k = 0; k < 3; k++) {
            snprintf(what, sizeof what, "cube8 r = %.2f a: I_%d = 8 (2/5 m r^2 + m 2h^2)", rr / a, k);
            EXPECT_REL(p.inertia_kg_m2[k], I, p.rel_error, what);
        }
        EXPECT_ABS(p.com_m[0], 0.0, 1e-9 * a, "cube8 centre of mass at the centre");
        EXPECT_REL(p.bounding_radius_m, sqrt(3.0) * h + rr, 1e-12, "cube8 bounding radius");
    }
    /* two overlapping spheres, d = 1.2 r apart along z */
    {
        const double r0 = 0.003, d = 1.2 * r0;
        double o[2][3] = {{0, 0, -0.5 * d}, {0, 0, 0.5 * d}}, r[2] = {r0, r0};
        add_type(ctx, "pair", 2, o, r, &p);
        const double Vs = 4.0 / 3.0 * M_PI * r0 * r0 * r0;
        const double Vl = M_PI * (4 * r0 + d) * (2 * r0 - d) * (2 * r0 - d) / 12.0;
        EXPECT_REL(p.volume_m3, 2 * Vs - Vl, p.rel_error, "two spheres: union = 2 V - lens");
        /* moment about the axis (z): the union is a solid of revolution; each half is a sphere
         * cut at the mid plane, |z - c| <= r, z >= 0 side: int pi/2 rho(z)^4 dz, rho^2 = r^2 -
         * (z - d/2)^2 for z in [0, d/2 + r] */
        const double u0 = -0.5 * d, u1 = r0; /* u = z - d/2 */
        /* int (r^2 - u^2)^2 du = r^4 u - 2/3 r^2 u^3 + u^5/5 */
        double F1 = pow(r0, 4) * u1 - 2.0 / 3.0 * r0 * r0 * pow(u1, 3) + pow(u1, 5) / 5.0;
        double F0 = pow(r0, 4) * u0 - 2.0 / 3.0 * r0 * r0 * pow(u0, 3) + pow(u0, 5) / 5.0;
        const double Iz = 2 * rho * M_PI / 2.0 * (F1 - F0);
        EXPECT_REL(p.inertia_kg_m2[0], Iz, p.rel_error, "two spheres: I about the line of centres");
    }
    /* overlapping cube8 (r = 0.35 a) and the grit presets against Monte Carlo */
    const char *names[3] = {"cube8", "grit_5x5x8", "grit_10x10x14"};
    for (int c = 0; c < 3; c++) {
        double o[64][3], r[64];
        size_t n;
        EXPECT_CODE(dem_clump_preset(names[c], a, 0.35 * a, o, r, 64, &n), DEM_OK, names[c]);
        snprintf(what, sizeof what, "mc_%s", names[c]);
        add_type(ctx, what, n, o, r, &p);
        double V, sV, I[3][3];
        monte_carlo(n, o, r, 4000000, &V, &sV, I);
        printf("%s: %zu members, grid error estimate %.3g, Monte Carlo standard error %.3g\n",
               names[c], n, p.rel_error, sV / V);
        const double tol = p.rel_error + 4 * sV / V;
        snprintf(what, sizeof what, "%s: volume vs Monte Carlo", names[c]);
        EXPECT_REL(p.volume_m3, V, tol, what);
        /* principal moments: the Monte Carlo tensor is diagonal in these symmetric shapes */
        double mc[3] = {I[0][0], I[1][1], I[2][2]};
        for (int i = 0; i < 3; i++)
            for (int j = i + 1; j < 3; j++)
                if (mc[j] < mc[i]) {
                    double t = mc[i];
                    mc[i] = mc[j];
                    mc[j] = t;
                }
        for (int k = 0; k < 3; k++) {
            snprintf(what, sizeof what, "%s: principal moment %d vs Monte Carlo", names[c], k);
            EXPECT_REL(p.inertia_kg_m2[k], rho * mc[k], tol + 4 * sV / V, what);
        }
        if (c > 0) {
            /* the preset's bounding box is the grain: 5 x 5 x 8 or 10 x 10 x 14 mm */
            double lo[3] = {1, 1, 1}, hi[3] = {-1, -1, -1};
            for (size_t k = 0; k < n; k++)
                for (int q = 0; q < 3; q++) {
                    lo[q] = fmin(lo[q], o[k][q] - r[k]);
                    hi[q] = fmax(hi[q], o[k][q] + r[k]);
                }
            const double want[2][3] = {{0.005, 0.005, 0.008}, {0.010, 0.010, 0.014}};
            for (int q = 0; q < 3; q++) {
                snprintf(what, sizeof what, "%s: bounding box edge %d", names[c], q);
                EXPECT_REL(hi[q] - lo[q], want[c - 1][q], 1e-12, what);
            }
            EXPECT_TRUE(n == (c == 1 ? 16u : 12u), "grit preset member count (16 / 12)");
        }
    }
    /* bad templates */
    {
        double o[1][3] = {{0, 0, 0}}, r[1] = {-1};
        dem_clump_template t = {.name = "bad", .n = 1, .offset_m = (const double(*)[3])o,
                                .radius_m = r, .material = 0};
        EXPECT_CODE(dem_clump_type_add(ctx, &t, NULL), DEM_E_INPUT, "negative radius refused");
        EXPECT_HAS(dem_ctx_errmsg(ctx), "radius_m", "message names the field");
        r[0] = 0.001;
        t.name = "sphere";
        EXPECT_CODE(dem_clump_type_add(ctx, &t, NULL), DEM_E_INPUT, "duplicate name refused");
        int ty;
        EXPECT_CODE(dem_clump_type_find(ctx, "nosuch", &ty), DEM_E_INPUT, "unknown type");
        EXPECT_HAS(dem_ctx_errmsg(ctx), "known: sphere", "message lists the known types");
    }
    dem_ctx_free(&ctx);
    return check_summary();
}
