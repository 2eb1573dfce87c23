/* Bucket volume vs fill level (mdl/bucket_volume.h) against analytic volumes:
 *  - a box-shaped bucket (the parametric bucket with the front wall upright): V(h) = a b (h - t)
 *    within 0.5 % by the spline and within 1e-9 by exact quadrature;
 *  - the sheet's bucket (trapezoid profile, front wall 15 deg): V(h) quadratic in h, the hand
 *    formula from the sheet's dimensions; V_k vs mdl_bucket_volumes (profile area x width);
 *  - a frustum cup with all four walls sloped (cross-section area quadratic, V cubic), a mesh
 *    built here, independent of mdl/bucket.c;
 *  - the same bucket mesh turned by an arbitrary rotation, with up turned alike: same V(h);
 *  - the sheet's bucket written as an ASCII STL (unshared vertices) and read back with
 *    mdl_bucket_read_stl: the same V_k (the STL path of a case, whose V_k was 0 before);
 *  - the inside test on chosen points, and refusals (open mesh, zero up, upside down). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mdl/bucket.h>
#include <mdl/bucket_volume.h>
#include <mdl/ctx.h>
#include <mdl/elevator.h>

#include "lab_bucket.h"
#include "check.h"

/* V(h) of the parametric bucket's cavity, by hand: inner width W - 2t, rear wall inner face at
 * w0 + t, front inner face = the outer front line w = w0 + B + u tan(a) moved inward by t
 * normal to it (t / cos(a) along w); floor at u = t. */
static double trapezoid_V(const mdl_bucket *b, double h)
{
    const double t = b->wall_m, ta = tan(b->front_tilt_rad), H = b->height_m;
    const double B = b->projection_m - H * ta;
    const double d0 = B - t - t / cos(b->front_tilt_rad); /* depth at u = 0 of the inner lines */
    if (h <= t) return 0;
    if (h > H) h = H;
    return (b->width_m - 2 * t) * (d0 * (h - t) + 0.5 * ta * (h * h - t * t));
}

/* A frustum cup: outer square side So at the bottom (z = 0), walls sloping outward by beta,
 * height Hc, walls t thick (inner bottom at z = t, inner side at the bottom Si). 16 vertices,
 * 28 triangles, oriented from the intended outward normal of each quad. */
static double *g_v;
static int *g_t, g_nt;
static void quad(int a, int b, int c, int d, const double out[3])
{
    double e1[3], e2[3], n[3];
    for (int k = 0; k < 3; k++) e1[k] = g_v[3 * b + k] - g_v[3 * a + k];
    for (int k = 0; k < 3; k++) e2[k] = g_v[3 * c + k] - g_v[3 * a + k];
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    if (n[0] * out[0] + n[1] * out[1] + n[2] * out[2] < 0) {
        int s = b;
        b = d;
        d = s;
    }
    int *q = g_t + 3 * g_nt;
    q[0] = a, q[1] = b, q[2] = c, q[3] = a, q[4] = c, q[5] = d;
    g_nt += 2;
}

static void frustum_cup(double So, double Hc, double beta, double t, double *v, int *tri)
{
    const double tb = tan(beta);
    /* inner side at z: the outer side moved inward by t normal to the sloped wall */
    const double off = t / cos(beta);
    const double sq[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int k = 0; k < 4; k++) {
        const double ho0 = 0.5 * So, hoH = 0.5 * So + Hc * tb;
        const double hi_t = 0.5 * So + t * tb - off, hi_H = 0.5 * So + Hc * tb - off;
        double *p = v + 3 * k; /* outer bottom */
        p[0] = sq[k][0] * ho0, p[1] = sq[k][1] * ho0, p[2] = 0;
        p = v + 3 * (4 + k); /* outer top */
        p[0] = sq[k][0] * hoH, p[1] = sq[k][1] * hoH, p[2] = Hc;
        p = v + 3 * (8 + k); /* inner bottom */
        p[0] = sq[k][0] * hi_t, p[1] = sq[k][1] * hi_t, p[2] = t;
        p = v + 3 * (12 + k); /* inner top */
        p[0] = sq[k][0] * hi_H, p[1] = sq[k][1] * hi_H, p[2] = Hc;
    }
    g_v = v, g_t = tri, g_nt = 0;
    const double dn[3] = {0, 0, -1}, upv[3] = {0, 0, 1};
    quad(0, 1, 2, 3, dn);        /* outer bottom */
    quad(8, 9, 10, 11, upv);     /* inner bottom, facing the cavity */
    for (int k = 0; k < 4; k++) {
        const int k1 = (k + 1) % 4;
        const double mx = 0.5 * (sq[k][0] + sq[k1][0]), my = 0.5 * (sq[k][1] + sq[k1][1]);
        const double out[3] = {mx, my, 0}, in[3] = {-mx, -my, 0};
        quad(k, k1, 4 + k1, 4 + k, out);          /* outer side */
        quad(8 + k, 8 + k1, 12 + k1, 12 + k, in); /* inner side */
        quad(4 + k, 4 + k1, 12 + k1, 12 + k, upv); /* rim */
    }
}

static double frustum_V(double So, double beta, double t, double h)
{
    /* inner side length s(z) = So + 2 z tan(beta) - 2 t / cos(beta), from z = t */
    const double a = So - 2 * t / cos(beta), k = 2 * tan(beta);
    const double F = (a + k * h) * (a + k * h) * (a + k * h) - (a + k * t) * (a + k * t) * (a + k * t);
    return F / (3 * k);
}

int main(void)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    char what[160];

    /* 1. box-shaped bucket: the parametric bucket with the front wall upright */
    mdl_bucket box = lab_bucket();
    box.front_tilt_rad = 0;
    mdl_bucket_volume *bv = NULL;
    int rc = mdl_bucket_volume_create_parametric(m, &box, &bv);
    EXPECT_CODE(rc, MDL_OK, "box bucket: V(h) built");
    if (rc) printf("     %s\n", mdl_ctx_errmsg(m));
    if (bv) {
        const double t = box.wall_m, a = box.width_m - 2 * t, b = box.projection_m - 2 * t;
        double hk, Vk, fl;
        mdl_bucket_volume_get_brim(bv, &hk, &Vk);
        mdl_bucket_volume_get_floor(bv, &fl);
        EXPECT_ABS(fl, t, 1e-12, "box bucket: floor level = wall thickness [m]");
        EXPECT_ABS(hk, box.height_m, 1e-12, "box bucket: brim level = height [m]");
        EXPECT_REL(Vk, a * b * (box.height_m - t), 1e-9, "box bucket: V_k [m^3] exact");
        const double fr[] = {0.1, 0.25, 0.5, 0.75, 0.9, 0.999};
        for (size_t i = 0; i < sizeof fr / sizeof fr[0]; i++) {
            const double h = t + fr[i] * (box.height_m - t), want = a * b * (h - t);
            double Vs, Ve;
            mdl_bucket_volume_eval(bv, h, &Vs);
            mdl_bucket_volume_eval_exact(bv, h, &Ve);
            snprintf(what, sizeof what, "box bucket: V(h = %.4f m) [m^3], spline (issue: 0.5 %%)", h);
            EXPECT_REL(Vs, want, 0.005, what);
            snprintf(what, sizeof what, "box bucket: V(h = %.4f m) [m^3], exact quadrature", h);
            EXPECT_REL(Ve, want, 1e-9, what);
        }
        /* inside: centre of the cavity, inside the rear wall, outside, above the brim, in the
         * floor plate (bucket frame: x outward, rear wall inner face at x = w0 + t) */
        const double w0 = box.rear_offset_m;
        const struct { double x[3]; int want; const char *what; } pts[] = {
            {{w0 + t + 0.5 * b, 0, 0.5 * box.height_m}, 1, "cavity centre"},
            {{w0 + t + 0.003, 0.045, 0.01}, 1, "cavity corner, 3 mm off the walls"},
            {{w0 + 0.5 * t, 0, 0.03}, 0, "inside the rear wall"},
            {{w0 - 0.01, 0, 0.03}, 0, "behind the bucket"},
            {{w0 + t + 0.5 * b, 0, box.height_m + 0.002}, 0, "above the brim"},
            {{w0 + t + 0.5 * b, 0, 0.5 * t}, 0, "in the floor plate"},
            {{w0 + t + 0.5 * b, 0.5 * box.width_m + 0.01, 0.03}, 0, "beside the bucket"}};
        for (size_t i = 0; i < sizeof pts / sizeof pts[0]; i++) {
            int in = -1;
            mdl_bucket_volume_eval_inside(bv, pts[i].x, &in);
            snprintf(what, sizeof what, "box bucket: inside test, %s: %d", pts[i].what, in);
            EXPECT_TRUE(in == pts[i].want, what);
        }
    }
    mdl_bucket_volume_free(&bv);
    EXPECT_TRUE(bv == NULL, "free sets the handle to NULL");

    /* 2. the sheet's bucket: trapezoid profile (front wall 15 deg), and 30 deg */
    const double tilts[] = {15.0, 30.0};
    for (int it = 0; it < 2; it++) {
        mdl_bucket bk = lab_bucket();
        bk.front_tilt_rad = tilts[it] * M_PI / 180;
        if (it) bk.projection_m = 0.09; /* keeps the bottom at least two walls deep */
        rc = mdl_bucket_volume_create_parametric(m, &bk, &bv);
        EXPECT_CODE(rc, MDL_OK, "trapezoid bucket: V(h) built");
        if (rc) {
            printf("     %s\n", mdl_ctx_errmsg(m));
            continue;
        }
        double hk, Vk, cav;
        mdl_bucket_volume_get_brim(bv, &hk, &Vk);
        mdl_bucket_volumes(m, &bk, NULL, &cav);
        snprintf(what, sizeof what, "front %.0f deg: V_k [m^3] vs the hand formula", tilts[it]);
        EXPECT_REL(Vk, trapezoid_V(&bk, bk.height_m), 1e-9, what);
        snprintf(what, sizeof what, "front %.0f deg: V_k [m^3] vs mdl_bucket_volumes cavity",
                 tilts[it]);
        EXPECT_REL(Vk, cav, 1e-9, what);
        if (it == 0)
            printf("     sheet bucket (the machine sheet gives no V_k): V_k = %.6g m^3 = "
                   "%.4f L, brim at %.4f m\n", Vk, 1e3 * Vk, hk);
        double maxs = 0;
        for (int k = 1; k <= 9; k++) {
            const double h = bk.wall_m + k * 0.1 * (bk.height_m - bk.wall_m) + 1.3e-4;
            const double want = trapezoid_V(&bk, h);
            double Vs, Ve, hb;
            mdl_bucket_volume_eval(bv, h, &Vs);
            mdl_bucket_volume_eval_exact(bv, h, &Ve);
            snprintf(what, sizeof what, "front %.0f deg: V(h = %.5f m) [m^3], exact", tilts[it], h);
            EXPECT_REL(Ve, want, 1e-9, what);
            maxs = fmax(maxs, fabs(Vs - want) / want);
            mdl_bucket_volume_eval_inverse(bv, want, &hb);
            snprintf(what, sizeof what, "front %.0f deg: level from V(h) [m] (spline h(V))",
                     tilts[it]);
            EXPECT_ABS(hb, h, 1e-6, what);
        }
        snprintf(what, sizeof what, "front %.0f deg: spline V(h) worst relative error at 9 "
                 "levels (0.5 %%)", tilts[it]);
        EXPECT_ABS(maxs, 0, 0.005, what);
        const double hm = 0.5 * bk.height_m, ta = tan(bk.front_tilt_rad);
        const double dA = (bk.width_m - 2 * bk.wall_m) *
                          (bk.projection_m - bk.height_m * ta - bk.wall_m -
                           bk.wall_m / cos(bk.front_tilt_rad) + hm * ta);
        double A;
        mdl_bucket_volume_eval_area(bv, hm, &A);
        snprintf(what, sizeof what, "front %.0f deg: water surface at mid height [m^2]",
                 tilts[it]);
        EXPECT_REL(A, dA, 1e-9, what);
        mdl_bucket_volume_free(&bv);
    }

    /* 3. a frustum cup (mesh built here): V cubic in h */
    {
        double v[3 * 16];
        int tri[3 * 28];
        const double So = 0.08, Hc = 0.06, beta = 20 * M_PI / 180, t = 0.003;
        frustum_cup(So, Hc, beta, t, v, tri);
        const double up[3] = {0, 0, 1};
        rc = mdl_bucket_volume_create(m, v, 16, tri, 28, up, &bv);
        EXPECT_CODE(rc, MDL_OK, "frustum cup: V(h) built");
        if (rc) printf("     %s\n", mdl_ctx_errmsg(m));
        for (int k = 1; bv && k <= 4; k++) {
            const double h = t + k * 0.25 * (Hc - t) - (k == 4 ? 1e-7 : 0);
            double Ve, Vs;
            mdl_bucket_volume_eval_exact(bv, h, &Ve);
            mdl_bucket_volume_eval(bv, h, &Vs);
            snprintf(what, sizeof what, "frustum cup: V(h = %.4f m) [m^3], exact", h);
            EXPECT_REL(Ve, frustum_V(So, beta, t, h), 1e-9, what);
            snprintf(what, sizeof what, "frustum cup: V(h = %.4f m) [m^3], spline (0.5 %%)", h);
            EXPECT_REL(Vs, frustum_V(So, beta, t, h), 0.005, what);
        }
        mdl_bucket_volume_free(&bv);
        /* the same cup with its triangles reversed (inward mesh): same volumes */
        for (int k = 0; k < 28; k++) {
            int s = tri[3 * k + 1];
            tri[3 * k + 1] = tri[3 * k + 2];
            tri[3 * k + 2] = s;
        }
        rc = mdl_bucket_volume_create(m, v, 16, tri, 28, up, &bv);
        double Vk = 0;
        if (!rc) mdl_bucket_volume_get_brim(bv, NULL, &Vk);
        EXPECT_REL(Vk, frustum_V(So, beta, t, Hc), 1e-9, "frustum cup, inward mesh: V_k [m^3]");
        mdl_bucket_volume_free(&bv);
    }

    /* 4. the sheet's bucket turned: mesh rotated by R, up = R e_z */
    {
        mdl_bucket bk = lab_bucket();
        double v[3 * MDL_BUCKET_NV], w[3 * MDL_BUCKET_NV];
        int tri[3 * MDL_BUCKET_NT];
        mdl_bucket_mesh(m, &bk, v, tri);
        const double ax = 0.3, ay = -1.1, az = 2.0; /* Euler angles */
        const double cx = cos(ax), sx = sin(ax), cy = cos(ay), sy = sin(ay), cz = cos(az),
                     sz = sin(az);
        const double R[9] = {cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx,
                             sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx,
                             -sy,     cy * sx,                cy * cx};
        for (int i = 0; i < MDL_BUCKET_NV; i++)
            for (int r = 0; r < 3; r++)
                w[3 * i + r] = R[3 * r] * v[3 * i] + R[3 * r + 1] * v[3 * i + 1] +
                               R[3 * r + 2] * v[3 * i + 2];
        const double up[3] = {R[2], R[5], R[8]};
        rc = mdl_bucket_volume_create(m, w, MDL_BUCKET_NV, tri, MDL_BUCKET_NT, up, &bv);
        EXPECT_CODE(rc, MDL_OK, "turned bucket: V(h) built");
        if (!rc) {
            const double h = 0.041;
            double Ve;
            mdl_bucket_volume_eval_exact(bv, h, &Ve);
            EXPECT_REL(Ve, trapezoid_V(&bk, h), 1e-9, "turned bucket: V(0.041 m) [m^3]");
            const double lc[3] = {0.03, 0.01, 0.05};
            double x[3];
            for (int r = 0; r < 3; r++) x[r] = R[3 * r] * lc[0] + R[3 * r + 1] * lc[1] + R[3 * r + 2] * lc[2];
            int in = 0;
            mdl_bucket_volume_eval_inside(bv, x, &in);
            EXPECT_TRUE(in == 1, "turned bucket: a cavity point is inside");
        }
        mdl_bucket_volume_free(&bv);

        /* 4b. through an STL file: triangles with their own vertices, merged on reading */
        FILE *fp = fopen("filling_volume_bucket.stl", "w");
        if (fp) {
            fprintf(fp, "solid bucket\n");
            for (int k = 0; k < MDL_BUCKET_NT; k++) {
                fprintf(fp, " facet normal 0 0 0\n  outer loop\n");
                for (int c = 0; c < 3; c++) {
                    const double *q = v + 3 * tri[3 * k + c];
                    fprintf(fp, "   vertex %.17g %.17g %.17g\n", q[0], q[1], q[2]);
                }
                fprintf(fp, "  endloop\n endfacet\n");
            }
            fprintf(fp, "endsolid bucket\n");
            fclose(fp);
        }
        double *sv = NULL;
        int *st = NULL;
        size_t snv = 0, snt = 0;
        const double upz1[3] = {0, 0, 1};
        rc = mdl_bucket_read_stl(m, "filling_volume_bucket.stl", 1.0, &sv, &snv, &st, &snt);
        EXPECT_CODE(rc, MDL_OK, "STL bucket read back");
        if (!rc) rc = mdl_bucket_volume_create(m, sv, snv, st, snt, upz1, &bv);
        EXPECT_CODE(rc, MDL_OK, "STL bucket: V(h) built");
        if (rc) printf("     %s\n", mdl_ctx_errmsg(m));
        double Vk_stl = 0;
        if (bv) mdl_bucket_volume_get_brim(bv, NULL, &Vk_stl);
        EXPECT_REL(Vk_stl, trapezoid_V(&bk, bk.height_m), 1e-9, "STL bucket: V_k [m^3]");
        mdl_bucket_volume_free(&bv);
        free(sv), free(st);
        remove("filling_volume_bucket.stl");

        /* 5. refusals */
        const double up0[3] = {0, 0, 0}, upz[3] = {0, 0, 1}, down[3] = {0, 0, -1};
        rc = mdl_bucket_volume_create(m, v, MDL_BUCKET_NV, tri, MDL_BUCKET_NT - 1, upz, &bv);
        EXPECT_CODE(rc, MDL_E_INPUT, "a mesh missing a triangle is refused");
        EXPECT_HAS(mdl_ctx_errmsg(m), "not closed", "the message says why");
        EXPECT_TRUE(bv == NULL, "no object on failure");
        rc = mdl_bucket_volume_create(m, v, MDL_BUCKET_NV, tri, MDL_BUCKET_NT, up0, &bv);
        EXPECT_CODE(rc, MDL_E_INPUT, "up = 0 is refused");
        EXPECT_HAS(mdl_ctx_errmsg(m), "up", "the message names up");
        rc = mdl_bucket_volume_create(m, v, MDL_BUCKET_NV, tri, MDL_BUCKET_NT, down, &bv);
        EXPECT_CODE(rc, MDL_E_INPUT, "the bucket upside down holds nothing: refused");
        EXPECT_HAS(mdl_ctx_errmsg(m), "upside down", "the message says why");
        int s = tri[1];
        tri[1] = tri[2], tri[2] = s; /* one triangle flipped */
        rc = mdl_bucket_volume_create(m, v, MDL_BUCKET_NV, tri, MDL_BUCKET_NT, upz, &bv);
        EXPECT_CODE(rc, MDL_E_INPUT, "an inconsistently oriented mesh is refused");
        EXPECT_HAS(mdl_ctx_errmsg(m), "oriented", "the message says why");
    }
    mdl_ctx_free(&m);
    return check_summary();
}
