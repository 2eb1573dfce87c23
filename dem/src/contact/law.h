/* law.h: the contact-law type. A law is a const table of functions, one file per law
 * (dem/src/contact/<name>.c), listed once in law_list.h; material.c selects it by name for each
 * material pair and force.c, the part contacts, the energy account and the time-step check
 * call it through this table.
 *
 * Every law here is a Hertz–Mindlin-type law: it derives the elastic, damping and friction
 * constants of dem_hm_coef from the pair (E*, G*, beta, mu_s, mu_r, eta_r) and adds its own
 * constants in p[]. force.c evaluates the Hertz–Mindlin law itself inline (and in SSE2 lanes);
 * every other law through eval. */
#ifndef ELEVSIM_DEM_CONTACT_LAW_H
#define ELEVSIM_DEM_CONTACT_LAW_H

#include <stddef.h>

#include "dem_impl.h"

/* history slots of a contact (DEM_HIST doubles) */
#define DEM_H_XI 0   /* tangential spring, 3 */
#define DEM_H_MR 3   /* EPSD rolling spring torque, 3 (a law without EPSD may use them) */

/* Geometry and kinematics of one contact, seen from body i (j may be a wall: lj = 0). */
typedef struct {
    double n[3];     /* unit normal from i's centre towards j */
    double delta;    /* overlap [m]: > 0 in contact; < 0 only for laws with a reach */
    double R_star;   /* effective radius [m] */
    double m_star;   /* effective mass [kg] */
    double li, lj;   /* centre-to-contact-point distances of i and j [m] */
    double Ri;       /* radius of i (type A lever) [m]; Rj likewise (0 for walls) */
    double Rj;
    double I_roll;   /* EPSD: effective rolling inertia about the contact [kg m^2] */
    double vrel[3];  /* velocity of i's contact point minus j's [m/s] */
    double wrel[3];  /* w_i - w_j [rad/s] */
} dem_cgeom;

typedef struct {
    double F[3];     /* force on i (on j: -F) [N] */
    double Ti[3];    /* torque on i [N m] */
    double Tj[3];    /* torque on j [N m] */
    double fn;       /* normal force [N] (repulsion > 0) */
    double Pdiss;    /* power into damping, sliding and rolling resistance [W], >= 0 */
    double Pslide;   /* of Pdiss: the Coulomb sliding power -F_t . v_t in gross sliding, 0 in
                        stick [W] (the sliding work of the wear account, dem/wear.h) */
} dem_cforce;

/* Per material pair constants of the Hertz–Mindlin part, derived once from dem_pair_rec
 * (dem_hm_coef_of, hertz_mindlin.h) so that a contact costs no square root of a material
 * constant. With s = sqrt(m* sqrt(R* d)):
 *   S_n = kn sqrt(R* d), kn = 2 E*;   gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*) = cn s,
 *   S_t = kt sqrt(R* d), kt = 8 G*;   gamma_t = -2 sqrt(5/6) beta sqrt(S_t m*) = ct s,
 * i.e. cn = -2 sqrt(5/6) beta sqrt(2 E*), ct = -2 sqrt(5/6) beta sqrt(8 G*) (both >= 0). */
typedef struct {
    double kn, kt, cn, ct;
    double mu_s, mu_r, eta_r;
    const struct dem_rolling_model *roll; /* rolling/rolling.h; NULL: none (or mu_r = 0) */
} dem_hm_coef;

struct dem_contact_law;

/* What a law evaluates with: the Hertz–Mindlin constants, its own (p) and itself. */
typedef struct {
    dem_hm_coef hm;
    double p[DEM_LAW_MAX_PARAMS];
    const struct dem_contact_law *law;
} dem_contact_coef;

typedef struct dem_contact_law {
    const char *name, *summary, *reference;
    int n_params;
    dem_law_param params[DEM_LAW_MAX_PARAMS];
    /* Check a pair's settings against the law (the parameters' ranges are checked before);
     * 0, or write the reason into err and return DEM_E_INPUT. NULL: nothing more to check. */
    int (*check)(const dem_pair_rec *pp, char *err, size_t errlen);
    /* The per-pair constants. */
    void (*coef)(const dem_pair_rec *pp, dem_contact_coef *c);
    /* Largest separation beyond touching (-delta) at which a contact of effective radius
     * R_star still carries force [m], >= 0. NULL: 0 (the law acts only while overlapping). */
    double (*reach)(const dem_contact_coef *c, double R_star);
    /* Evaluate one contact over a step dt, updating its history h (DEM_HIST doubles). */
    void (*eval)(const dem_contact_coef *c, const dem_cgeom *g, double *h, double dt,
                 dem_cforce *out);
    /* Elastic (recoverable) energy stored in the contact [J]; 0 when it carries no force. */
    double (*energy)(const dem_contact_coef *c, double R_star, double delta, const double *h);
    /* Duration of a contact of m_star, R_star at impact speed v [s]: the time-step check asks
     * for >= 10 steps of it. */
    double (*contact_time)(const dem_pair_rec *pp, double m_star, double R_star, double v);
} dem_contact_law;

#define DEM_CONTACT_LAW(name) extern const dem_contact_law dem_contact_law_##name;
#include "law_list.h"
#undef DEM_CONTACT_LAW

/* The law called name, or NULL (registry.c). */
const dem_contact_law *dem_contact_law_by_name(const char *name);

/* The law of pair pp (a pair never set has the default law: no contact uses it). */
static inline const dem_contact_law *dem_pair_law(const dem_pair_rec *pp)
{
    return pp->law ? pp->law : &dem_contact_law_hertz_mindlin;
}

/* The constants of pair pp's law. */
static inline void dem_contact_coef_of(const dem_pair_rec *pp, dem_contact_coef *c)
{
    dem_pair_law(pp)->coef(pp, c);
}

/* Elastic energy of a contact of pair pp at overlap delta. */
static inline double dem_contact_energy(const dem_pair_rec *pp, double R_star, double delta,
                                        const double *h)
{
    dem_contact_coef c;
    dem_contact_coef_of(pp, &c);
    return c.law->energy(&c, R_star, delta, h);
}

static inline void dem_cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

#endif
