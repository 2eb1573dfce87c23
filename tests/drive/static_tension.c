/* Static tensions: at rest, the tension at height z of either leg balances half the take-up
 * force plus the weight of the belt and buckets below z on that side (vertical equilibrium of
 * the boot drum, carriage and the belt below a cut; by symmetry both legs carry half):
 *   T(z) = F_A/2 + g [rho' (z + pi r/2) + m_b (buckets below z, the one at the boot bottom half)].
 * Tolerance 0.5 %: the residual dynamics after 2 s of settling are ~1e-4 relative. */
#include "drive_test.h"
#include "check.h"

int main(void)
{
    drive_params p = dt_machine();
    drive_ctx *c = dt_create(&p);
    dt_advance(c, 2.0); /* converter off: the belt settles under gravity and the take-up */
    int n = 0;
    drive_get_tension(c, NULL, NULL, &n);
    double *s = malloc(n * sizeof *s), *T = malloc(n * sizeof *T);
    drive_get_tension(c, s, T, &n);
    double r = p.drum_radius_m, H = p.head_height_m, g = p.gravity_m_s2;
    double L = 2 * H + 2 * M_PI * r, a1 = 0.5 * M_PI * r, a3 = a1 + H + M_PI * r;
    int nb = drive_get_n_buckets(c);
    double zb[64];
    int side[64];
    for (int k = 0; k < nb; k++) {
        double pos[3];
        drive_get_bucket_pose(c, k, pos, NULL, NULL, NULL);
        zb[k] = pos[2];
        side[k] = pos[0] < -1e-4 ? 0 : (pos[0] > 1e-4 ? 1 : 2); /* 2: on the axis (top/bottom) */
    }
    const double zs[] = {0.10, 0.55, 0.80, 1.05, 1.50};
    char what[128];
    for (int leg = 0; leg < 2; leg++)
        for (size_t q = 0; q < sizeof zs / sizeof zs[0]; q++) {
            /* path position of height zs on the leg: up leg s = a3 + z, down leg s = a1 + H - z */
            double sp = leg == 0 ? a3 + zs[q] : a1 + H - zs[q];
            int best = 0;
            double dbest = 1e9;
            for (int i = 0; i < n; i++) {
                double d = fabs(fmod(s[i] + 0.5 * L / n - sp + 1.5 * L, L) - 0.5 * L);
                if (d < dbest) dbest = d, best = i;
            }
            /* the element starting at node `best` is cut at its midpoint */
            double l = L / n, sm = s[best] + 0.5 * l;
            double zc = leg == 0 ? sm - a3 : H - (sm - a1);
            double want = 0.5 * p.takeup_force_N + g * p.belt_mass_kg_m * (zc + a1);
            for (int k = 0; k < nb; k++) {
                if (side[k] == 2 && zb[k] < zc) want += 0.5 * g * p.bucket_mass_kg; /* the boot-bottom bucket: half per side */
                else if (side[k] == leg && zb[k] < zc) want += g * p.bucket_mass_kg;
            }
            snprintf(what, sizeof what, "%s leg tension at z = %.2f m (N)", leg ? "down" : "up", zs[q]);
            EXPECT_REL(T[best], want, 0.005, what);
        }
    free(s);
    free(T);
    drive_ctx_free(&c);
    return check_summary();
}
