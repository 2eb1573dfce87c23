/* The Hertz–Mindlin law as a registered contact law: the table of hertz_mindlin.h's functions
 * (the law itself is there, inline, for force.c's scalar and SSE2 loops). */
#include "hertz_mindlin.h"

static void coef(const dem_pair_rec *pp, dem_contact_coef *c)
{
    dem_hm_coef_of(pp, &c->hm);
    for (int k = 0; k < DEM_LAW_MAX_PARAMS; k++) c->p[k] = 0.0;
    c->law = &dem_contact_law_hertz_mindlin;
}

/* Only overlapping pairs carry force; a pair met at delta <= 0 (a neighbour of a pair whose
 * law reaches beyond touching) is not in contact: its history is cleared. */
static void eval(const dem_contact_coef *c, const dem_cgeom *g, double *h, double dt,
                 dem_cforce *out)
{
    if (g->delta >= 0.0) {
        dem_hm_eval_coef(&c->hm, g, h, dt, out);
        return;
    }
    for (int k = 0; k < DEM_HIST; k++) h[k] = 0.0;
    *out = (dem_cforce){{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0.0, 0.0, 0.0};
}

static double energy(const dem_contact_coef *c, double R_star, double delta, const double *h)
{
    return delta > 0.0 ? dem_hm_elastic_energy(&c->hm, R_star, delta, h) : 0.0;
}

static double contact_time(const dem_pair_rec *pp, double m_star, double R_star, double v)
{
    return dem_hertz_contact_time(m_star, R_star, pp->E_star, v);
}

const dem_contact_law dem_contact_law_hertz_mindlin = {
    "hertz_mindlin",
    "Hertz normal, Mindlin no-slip tangential, Tsuji-type damping, Coulomb limit",
    "Gelnar & Zegzulka (2019), eqs 2.1-2.15; Tsuji et al. (1992)",
    0, {{0}}, NULL, coef, NULL, eval, energy, contact_time};
