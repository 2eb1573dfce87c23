/* The parametric bucket as a closed triangle mesh (a thick cup with an open top).
 *
 * The profile in the (u, w) plane -- u along the belt, w outward -- is a trapezoid: rear wall
 * on the belt (w = w0), flat bottom (u = 0) of depth B, front wall tilted outward by alpha so
 * that the top reaches the projection P = B + H tan(alpha). The inner profile is the outer one
 * offset inward by the wall thickness t (the front line by t / cos(alpha) along w). Extruding
 * both across the width gives 8 + 8 vertices; faces are built as quads whose vertex order is
 * chosen from an intended outward normal, so the orientation is right by construction. */
#include <mdl/bucket.h>

#include <math.h>
#include <string.h>

static double bottom_depth(const mdl_bucket *b)
{
    return b->projection_m - b->height_m * tan(b->front_tilt_rad);
}

int mdl_bucket_check(mdl_ctx *ctx, const mdl_bucket *b)
{
    const struct { const char *name; double v; } dims[] = {
        {"width_m", b->width_m}, {"projection_m", b->projection_m}, {"height_m", b->height_m},
        {"wall_m", b->wall_m}};
    for (size_t i = 0; i < sizeof dims / sizeof dims[0]; i++)
        if (!(dims[i].v > 0) || !isfinite(dims[i].v))
            return MDL_FAIL(ctx, MDL_E_INPUT, "bucket.%s = %g: must be > 0", dims[i].name,
                            dims[i].v);
    if (!(b->rear_offset_m >= 0) || !isfinite(b->rear_offset_m))
        return MDL_FAIL(ctx, MDL_E_INPUT, "bucket.rear_offset_m = %g: must be >= 0",
                        b->rear_offset_m);
    if (!(b->front_tilt_rad >= 0 && b->front_tilt_rad < M_PI / 3))
        return MDL_FAIL(ctx, MDL_E_INPUT, "bucket.front_tilt = %g rad: must be in [0, 60 deg)",
                        b->front_tilt_rad);
    double t = b->wall_m, mind = fmin(b->width_m, fmin(b->projection_m, b->height_m));
    if (3 * t > mind)
        return MDL_FAIL(ctx, MDL_E_INPUT, "bucket.wall_m = %g: must be below a third of the "
                        "smallest dimension (%g m)", t, mind);
    if (bottom_depth(b) < 2 * t)
        return MDL_FAIL(ctx, MDL_E_INPUT, "bucket: bottom depth projection - height*tan(tilt) = "
                        "%g m: must be at least two walls (%g m)", bottom_depth(b), 2 * t);
    return MDL_OK;
}

/* profile points (u, w), counter-clockwise in the (u, w) plane: rear-bottom, front-bottom,
 * front-top, rear-top */
static void profile(const mdl_bucket *b, int inner, double u[4], double w[4])
{
    const double H = b->height_m, ta = tan(b->front_tilt_rad), w0 = b->rear_offset_m;
    const double B = bottom_depth(b), t = inner ? b->wall_m : 0.0;
    const double front0 = w0 + B - (inner ? t / cos(b->front_tilt_rad) : 0.0);
    u[0] = t, w[0] = w0 + t;
    u[1] = t, w[1] = front0 + t * ta;
    u[2] = H, w[2] = front0 + H * ta;
    u[3] = H, w[3] = w0 + t;
}

typedef struct {
    const double *v;
    int *tri;
    int nt;
} mesh_out;

static void sub(const double *a, const double *b, double *c)
{
    for (int k = 0; k < 3; k++) c[k] = a[k] - b[k];
}

/* Add quad a-b-c-d (a planar loop in either order) as two triangles facing `out`. */
static void quad(mesh_out *m, int a, int b, int c, int d, const double out[3])
{
    double e1[3], e2[3], n[3];
    sub(m->v + 3 * b, m->v + 3 * a, e1);
    sub(m->v + 3 * c, m->v + 3 * a, e2);
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    if (n[0] * out[0] + n[1] * out[1] + n[2] * out[2] < 0) { /* reverse the loop */
        int t = b;
        b = d;
        d = t;
    }
    int *q = m->tri + 3 * m->nt;
    q[0] = a, q[1] = b, q[2] = c, q[3] = a, q[4] = c, q[5] = d;
    m->nt += 2;
}

int mdl_bucket_mesh(mdl_ctx *ctx, const mdl_bucket *b, double *vert, int *tri)
{
    int rc = mdl_bucket_check(ctx, b);
    if (rc) return rc;
    /* vertex index: 8*inner + 4*side + k, side 0 at -y, 1 at +y; local (x, y, z) = (w, y, u) */
    for (int inner = 0; inner < 2; inner++) {
        double u[4], w[4];
        profile(b, inner, u, w);
        double hy = 0.5 * b->width_m - (inner ? b->wall_m : 0.0);
        for (int side = 0; side < 2; side++)
            for (int k = 0; k < 4; k++) {
                double *p = vert + 3 * (8 * inner + 4 * side + k);
                p[0] = w[k];
                p[1] = side ? hy : -hy;
                p[2] = u[k];
            }
    }
#define O(s, k) (4 * (s) + (k))
#define I(s, k) (8 + 4 * (s) + (k))
    mesh_out m = {vert, tri, 0};
    const double ta = tan(b->front_tilt_rad), ca = cos(b->front_tilt_rad);
    const double rear[3] = {-1, 0, 0}, bot[3] = {0, 0, -1}, up[3] = {0, 0, 1};
    const double front[3] = {ca, 0, -ca * ta}, ny[3] = {0, -1, 0}, py[3] = {0, 1, 0};
    /* outer walls: the profile edges 0-1 bottom, 1-2 front, 3-0 rear, extruded */
    quad(&m, O(0, 0), O(0, 1), O(1, 1), O(1, 0), bot);
    quad(&m, O(0, 1), O(0, 2), O(1, 2), O(1, 1), front);
    quad(&m, O(0, 3), O(0, 0), O(1, 0), O(1, 3), rear);
    /* outer sides (the profile polygons at -y and +y) */
    quad(&m, O(0, 0), O(0, 1), O(0, 2), O(0, 3), ny);
    quad(&m, O(1, 0), O(1, 1), O(1, 2), O(1, 3), py);
    /* inner walls face the cavity: opposite normals */
    const double nbot[3] = {0, 0, 1}, nfront[3] = {-ca, 0, ca * ta}, nrear[3] = {1, 0, 0};
    quad(&m, I(0, 0), I(0, 1), I(1, 1), I(1, 0), nbot);
    quad(&m, I(0, 1), I(0, 2), I(1, 2), I(1, 1), nfront);
    quad(&m, I(0, 3), I(0, 0), I(1, 0), I(1, 3), nrear);
    quad(&m, I(0, 0), I(0, 1), I(0, 2), I(0, 3), py);
    quad(&m, I(1, 0), I(1, 1), I(1, 2), I(1, 3), ny);
    /* rim at the top (u = H): four quads between the outer and inner top outlines */
    quad(&m, O(0, 3), O(0, 2), I(0, 2), I(0, 3), up); /* -y side */
    quad(&m, O(1, 3), O(1, 2), I(1, 2), I(1, 3), up); /* +y side */
    quad(&m, O(0, 3), O(1, 3), I(1, 3), I(0, 3), up); /* rear */
    quad(&m, O(0, 2), O(1, 2), I(1, 2), I(0, 2), up); /* front */
#undef O
#undef I
    if (m.nt != MDL_BUCKET_NT)
        return MDL_FAIL(ctx, MDL_E_INTERNAL, "bucket mesh: %d triangles, expected %d", m.nt,
                        MDL_BUCKET_NT);
    return MDL_OK;
}

/* area of the profile polygon (shoelace) */
static double profile_area(const mdl_bucket *b, int inner)
{
    double u[4], w[4], a = 0;
    profile(b, inner, u, w);
    for (int k = 0; k < 4; k++) a += u[k] * w[(k + 1) % 4] - u[(k + 1) % 4] * w[k];
    return 0.5 * fabs(a);
}

int mdl_bucket_volumes(mdl_ctx *ctx, const mdl_bucket *b, double *walls, double *cavity)
{
    int rc = mdl_bucket_check(ctx, b);
    if (rc) return rc;
    double vo = profile_area(b, 0) * b->width_m;
    double vi = profile_area(b, 1) * (b->width_m - 2 * b->wall_m);
    if (walls) *walls = vo - vi;
    if (cavity) *cavity = vi;
    return MDL_OK;
}

/* The cavity's profile as rear w_r, front g(u) = g0 + ta (u - u0) beyond it, for u in [u0, H]. */
static double filled_area(double g0, double ta, double du) { return g0 * du + 0.5 * ta * du * du; }

double mdl_bucket_content_offset(const mdl_bucket *b, double k_phi)
{
    double u[4], w[4];
    profile(b, 1, u, w);
    const double ta = tan(b->front_tilt_rad), u0 = u[0], wr = w[0], g0 = w[1] - w[0];
    const double full = filled_area(g0, ta, u[2] - u0);
    const double A = fmin(fmax(k_phi, 1e-9), 1.0) * full;
    /* the level: g0 du + ta du^2 / 2 = A (the root of the quadratic, or linear without tilt) */
    const double du = ta > 1e-12 ? (-g0 + sqrt(g0 * g0 + 2 * ta * A)) / ta : A / g0;
    const double g1 = g0 + ta * du;
    /* first moment about the pitch line: w_r A + (1/2) int g^2 du */
    const double ig2 = ta > 1e-12 ? (g1 * g1 * g1 - g0 * g0 * g0) / (3 * ta) : g0 * g0 * du;
    return (wr * A + 0.5 * ig2) / A;
}
