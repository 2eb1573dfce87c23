/* The virtual drop test recovers the pair's restitution: e = sqrt(h/H) (eq 6.3) from the DEM's
 * bounce equals the restitution given to the contact for e = 0.3 .. 0.9 (Table 6.2 spans 0.34 ..
 * 0.88) within 1 %, at dt = 0.05 T_R (~80 steps per contact). The "exact" damping makes the
 * continuous Hertz contact restitute e; what is left is the step's resolution of the contact,
 * largest at low e and low impact speed (measured for e = 0.3: -0.9 % at 0.05 T_R, -2.7 % at
 * 0.1 T_R from 0.1 m; from 0.3 m +0.9 % at 0.25 T_R, -5.5 % at 0.2 T_R -- the error is not
 * monotonic in the step, see docs/material-calibration.md; the calibration fits e at the run's
 * own step for that reason), and gravity during the contact (g t_c / v_in < 1e-3). The contact
 * time (touch and separation interpolated on the free flights) is checked against Hertz's
 * elastic value at e -> 1 (Johnson 1985, eq 11.24: t = 2.87 (m*^2 / (R* E*^2 v))^(1/5)) within
 * 1 % (measured 0.01 %). */
#include <mdl/labtest.h>

#include <math.h>
#include <stdio.h>

#include <mdl/ctx.h>

#include "check.h"
#include "lab_setup.h"

int main(void)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    mdl_lab_setup s = lab_book_setup(m);
    s.dt_fraction = 0.05;
    const double es[] = {0.3, 0.5, 0.7, 0.9};
    const double Hs[] = {0.1, 0.3};
    for (size_t j = 0; j < 2; j++)
        for (size_t i = 0; i < sizeof es / sizeof es[0]; i++) {
            if (j == 1 && i % 2) continue; /* two heights for e = 0.3 and 0.7 */
            s.pw.restitution = es[i];
            mdl_lab_drop_result r;
            int rc = mdl_labtest_drop_eval(m, &s, Hs[j], &r);
            EXPECT_CODE(rc, MDL_OK, mdl_ctx_errmsg(m));
            char what[96];
            snprintf(what, sizeof what, "drop from %.1f m, e = %.2f: sqrt(h/H)", Hs[j], es[i]);
            EXPECT_REL(r.restitution, es[i], 0.01, what);
            printf("     bounce %.6f m, impact %.4f m/s, contact %.4g s\n", r.bounce_height_m,
                   r.impact_speed_m_s, r.contact_time_s);
        }
    /* nearly elastic: the contact time is Hertz's */
    s.pw.restitution = 0.999;
    mdl_lab_drop_result r;
    EXPECT_CODE(mdl_labtest_drop_eval(m, &s, 0.1, &r), MDL_OK, "drop at e = 0.999");
    const double R = s.radius_m, mass = s.particle.density_kg_m3 * 4.0 / 3.0 * M_PI * R * R * R;
    const double Ep = 2 * s.particle.G_Pa * (1 + s.particle.nu), Ew = 2 * s.wall.G_Pa * (1 + s.wall.nu);
    const double Es = 1.0 / ((1 - s.particle.nu * s.particle.nu) / Ep + (1 - s.wall.nu * s.wall.nu) / Ew);
    const double t_hertz = 2.868 * pow(mass * mass / (R * Es * Es * r.impact_speed_m_s), 0.2);
    EXPECT_REL(r.contact_time_s, t_hertz, 0.01, "contact time vs Hertz at e = 0.999");
    /* a bad height is refused, naming the key */
    EXPECT_CODE(mdl_labtest_drop_eval(m, &s, -1.0, &r), MDL_E_INPUT, "negative drop height");
    EXPECT_HAS(mdl_ctx_errmsg(m), "drop_height_m", "message names the key");
    mdl_ctx_free(&m);
    return check_summary();
}
