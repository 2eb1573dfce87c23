/* The belt box under each bucket (cpl_bucket_backing_box) fills the wedge between the bucket's
 * back plate and the drums' belt face. On a wrap the plate is tangent to the belt at its
 * attachment point, so its leading end stands off the drum part: by (r + w0) - sqrt((r + w0)^2
 * - h^2) = 21.0 mm for the sheet's bucket (rear face w0 = 2 mm outward of the 0.125 m pitch
 * radius, plate h = 0.070 m). Spheres that enter that wedge are crushed when the plate comes
 * back onto the straight leg (docs/coupled-run.md, "The belt on the legs").
 *
 * Check: along the whole nominal path (2 mm steps), from points of the plate's rear face
 * (every mm along it, at the middle and 1 mm inside each side), inward along the plate's normal
 * to the belt (the drums' belt face, cylinders of radius r + w0, and the belt on the legs): the
 * largest gap = the formula within 0.1 mm, and every gap lies inside the default box (depth >= gap). Teeth: a box 15 mm
 * deep leaves part of the wedge open. */
#include "lab_bucket.h"
#include "check.h"

#include <math.h>

#include <cpl/sim.h>
#include <mdl/bucket.h>

/* the belt's solid: the drums' belt face (cylinders of radius R) and, on the legs (0 <= z <= H),
 * the belt itself (|x| in [R - 0.03, R], as the leg parts) */
static int in_belt(double x, double z, double R, double H)
{
    if (x * x + z * z <= R * R || x * x + (z - H) * (z - H) <= R * R) return 1;
    return z >= 0 && z <= H && fabs(x) <= R && fabs(x) >= R - 0.03;
}

/* distance from p along -n (in the x-z plane) into the belt's solid, marched in 0.05 mm steps
 * up to 50 mm (then 50 mm) */
static double gap_to_belt(const double p[3], const double n[3], double R, double H)
{
    for (double t = 0; t < 0.05; t += 5e-5)
        if (in_belt(p[0] - t * n[0], p[2] - t * n[2], R, H)) return t;
    return 0.05;
}

/* the largest gap behind the plate over the loop, and how many rear-face points a box of this
 * depth leaves uncovered */
static double max_gap(const mdl_bucket *bk, double r, double H, double depth, int *open)
{
    const double w0 = bk->rear_offset_m, L = 2 * H + 2 * M_PI * r, R = r + w0;
    double box[6], gmax = 0;
    cpl_bucket_backing_box(w0, bk->width_m, bk->height_m, depth, box);
    *open = 0;
    for (double s = 0; s < L; s += 0.002) {
        double p[3], a, Rm[9];
        cpl_path_eval(r, H, s, p, &a, NULL);
        cpl_bucket_rotation(a, Rm);
        const double n[3] = {Rm[0], Rm[3], Rm[6]}; /* local x: outward */
        for (double u = 0; u <= bk->height_m + 1e-12; u += 0.001)
            for (int side = -1; side <= 1; side++) {
                const double l[3] = {w0, side * (0.5 * bk->width_m - 0.001), u};
                double q[3];
                for (int i = 0; i < 3; i++)
                    q[i] = p[i] + Rm[3 * i] * l[0] + Rm[3 * i + 1] * l[1] + Rm[3 * i + 2] * l[2];
                const double g = gap_to_belt(q, n, R, H);
                /* inside the box: local x from w0 down to w0 - depth reaches the drum */
                if (g > 2 * box[3] + 1e-12) (*open)++;
                if (g > gmax) gmax = g;
            }
    }
    return gmax;
}

int main(void)
{
    const double r = 0.125, H = 1.60;
    const mdl_bucket bk = lab_bucket();
    const double R = r + bk.rear_offset_m, h = bk.height_m;
    const double want = R - sqrt(R * R - h * h);
    int open = 0, open15 = 0;
    const double g = max_gap(&bk, r, H, CPL_BUCKET_BACKING_DEPTH_M, &open);
    max_gap(&bk, r, H, 0.015, &open15);
    printf("largest gap behind the plate %.3f mm (formula %.3f mm); rear-face points left open: "
           "%d with the %.0f mm box, %d with a 15 mm box\n", 1e3 * g, 1e3 * want, open,
           1e3 * CPL_BUCKET_BACKING_DEPTH_M, open15);
    EXPECT_ABS(g, want, 1e-4, "largest gap behind the plate on a wrap (m)");
    EXPECT_CODE(open, 0, "rear-face points whose gap the default box leaves open");
    EXPECT_TRUE(open15 > 0, "a 15 mm box leaves part of the wedge open");
    return check_summary();
}
