/* Materials, pair interactions, and the restitution -> damping map of the contact law. */
#include <dem/material.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "contact/law.h"
#include "dem_impl.h"
#include "rolling/rolling.h"

dem_pair dem_pair_default(void)
{
    dem_pair p = {.restitution = 0.5, .mu_s = 0.5, .mu_r = 0.0, .rolling = "cdt",
                  .rolling_damping = 0.3, .damping = "exact"};
    return p;
}

int dem_material_add(dem_ctx *ctx, const dem_material *m, int *id)
{
    const char *name = m->name ? m->name : "?";
    if (ctx->nmat >= DEM_MAX_MATERIALS)
        return DEM_FAIL(ctx, DEM_E_INPUT, "material '%s': at most %d materials", name,
                        DEM_MAX_MATERIALS);
    if (!m->name || !*m->name || strlen(m->name) >= sizeof ctx->mat[0].name)
        return DEM_FAIL(ctx, DEM_E_INPUT, "material: name must be 1..63 characters");
    for (int i = 0; i < ctx->nmat; i++)
        if (!strcmp(ctx->mat[i].name, m->name))
            return DEM_FAIL(ctx, DEM_E_INPUT, "material '%s' defined twice", name);
    if (!(m->density_kg_m3 > 0) || !isfinite(m->density_kg_m3))
        return DEM_FAIL(ctx, DEM_E_INPUT, "material '%s': density_kg_m3 = %g: must be > 0", name,
                        m->density_kg_m3);
    if (!(m->nu > -1.0 && m->nu < 0.5))
        return DEM_FAIL(ctx, DEM_E_INPUT, "material '%s': poisson = %g: must be in (-1, 0.5)",
                        name, m->nu);
    double E = m->E_Pa, G = m->G_Pa;
    if ((E > 0) == (G > 0))
        return DEM_FAIL(ctx, DEM_E_INPUT,
                        "material '%s': give exactly one of youngs_modulus_Pa and "
                        "shear_modulus_Pa (> 0)", name);
    if (!isfinite(E) || !isfinite(G))
        return DEM_FAIL(ctx, DEM_E_INPUT, "material '%s': moduli must be finite", name);
    if (E > 0) G = E / (2.0 * (1.0 + m->nu));
    else E = 2.0 * G * (1.0 + m->nu);
    dem_material_rec *r = &ctx->mat[ctx->nmat];
    snprintf(r->name, sizeof r->name, "%s", m->name);
    r->rho = m->density_kg_m3;
    r->E = E;
    r->G = G;
    r->nu = m->nu;
    if (id) *id = ctx->nmat;
    ctx->nmat++;
    return DEM_OK;
}

int dem_material_find(const dem_ctx *ctx, const char *name, int *id)
{
    for (int i = 0; i < ctx->nmat; i++)
        if (!strcmp(ctx->mat[i].name, name)) {
            *id = i;
            return DEM_OK;
        }
    char known[512] = "";
    size_t len = 0;
    for (int i = 0; i < ctx->nmat && len < sizeof known - 70; i++)
        len += (size_t)snprintf(known + len, sizeof known - len, "%s%s", i ? ", " : "",
                                ctx->mat[i].name);
    return dem_fail((dem_ctx *)ctx, DEM_E_INPUT, __func__, "material '%s' unknown (known: %s)",
                    name, len ? known : "none");
}

int dem_material_count(const dem_ctx *ctx) { return ctx->nmat; }

int dem_material_get(const dem_ctx *ctx, int id, dem_material *out)
{
    if (id < 0 || id >= ctx->nmat) return DEM_E_INPUT;
    const dem_material_rec *r = &ctx->mat[id];
    out->name = r->name;
    out->density_kg_m3 = r->rho;
    out->E_Pa = r->E;
    out->G_Pa = r->G;
    out->nu = r->nu;
    return DEM_OK;
}

/* Restitution delivered by the Hertzian law with damping ratio beta, in the dimensionless form
 * x'' = -x^(3/2) - c x^(1/4) x', x(0) = 0, x'(0) = 1, force clamped at >= 0 (hertz_mindlin.h).
 * Scaling overlap by (m v^2/k)^(2/5) and time accordingly leaves c = -sqrt(5) beta as the only
 * parameter (k = 4/3 E* sqrt(R*), damping 2 sqrt(5/6) beta sqrt(2 E* sqrt(R*) m*) d^(1/4)),
 * so e depends on beta alone and is independent of speed, size and stiffness. */
static double restitution_of_beta(double beta)
{
    const double c = -sqrt(5.0) * beta;
    double x = 0.0, v = 1.0;
    const double h = 2e-4; /* contact lasts ~3.2 time units: ~16000 RK4 steps, error ~1e-9 */
#define ACC(xx, vv) ((xx) > 0 ? fmax(0.0, (xx) * sqrt(xx) + c * sqrt(sqrt(xx)) * (vv)) : 0.0)
    for (int i = 0; i < 200000; i++) {
        double k1x = v, k1v = -ACC(x, v);
        double x2 = x + 0.5 * h * k1x, v2 = v + 0.5 * h * k1v;
        double k2x = v2, k2v = -ACC(x2, v2);
        double x3 = x + 0.5 * h * k2x, v3 = v + 0.5 * h * k2v;
        double k3x = v3, k3v = -ACC(x3, v3);
        double x4 = x + h * k3x, v4 = v + h * k3v;
        double k4x = v4, k4v = -ACC(x4, v4);
        double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
        double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        if (xn <= 0.0 && i > 0) return -vn; /* separated: free flight keeps the speed */
        x = xn;
        v = vn;
        /* clamped force and v < 0 : no more force can act; speed is final */
        if (v < 0.0 && ACC(x, v) == 0.0) return -v;
    }
#undef ACC
    return -v;
}

static double restitution_error(double beta, void *target)
{
    return restitution_of_beta(beta) - *(const double *)target;
}

const char *dem_damping_mode_name(const char *name)
{
    static const char *const modes[] = {"exact", "tsuji"};
    for (int k = 0; name && k < 2; k++)
        if (!strcmp(name, modes[k])) return modes[k];
    return NULL;
}

int dem_damping_beta(const char *mode, double e, double *beta)
{
    if (!(e > 0.0 && e <= 1.0)) return DEM_E_INPUT;
    if (e == 1.0) {
        *beta = 0.0;
        return DEM_OK;
    }
    const double le = log(e);
    const double b_tsuji = le / sqrt(le * le + M_PI * M_PI);
    if (!mode || !strcmp(mode, "tsuji")) {
        *beta = b_tsuji;
        return DEM_OK;
    }
    if (strcmp(mode, "exact")) return DEM_E_INPUT;
    /* e(beta) falls monotonically from 1 at beta = 0: Brent's method on [-1, 0] (GSL) needs
     * ~10 restitution integrals where bisection to the same 1e-12 needed 40. */
    double target = e;
    gsl_function F = {.function = restitution_error, .params = &target};
    if (restitution_error(-1.0, &target) > 0) return DEM_E_NOCONV;
    gsl_root_fsolver *sv = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!sv) return DEM_E_NOMEM;
    int status = gsl_root_fsolver_set(sv, &F, -1.0, -1e-12);
    for (int it = 0; !status && it < 100; it++) {
        status = gsl_root_fsolver_iterate(sv);
        if (status) break;
        status = gsl_root_test_interval(gsl_root_fsolver_x_lower(sv), gsl_root_fsolver_x_upper(sv),
                                        1e-12, 0.0);
        if (status == GSL_SUCCESS) break;
        if (status != GSL_CONTINUE) break;
        status = 0;
    }
    *beta = gsl_root_fsolver_root(sv);
    gsl_root_fsolver_free(sv);
    return status == GSL_SUCCESS ? DEM_OK : DEM_E_NOCONV;
}

/* The pair's law by name with its parameters checked against their ranges. */
static int pair_law(dem_ctx *ctx, const dem_pair *p, const char *an, const char *bn,
                    const dem_contact_law **out)
{
    const dem_contact_law *l = dem_contact_law_by_name(p->law);
    if (!l) {
        char known[256] = "";
        dem_law_info li;
        for (int k = 0; !dem_contact_law_get(k, &li); k++)
            snprintf(known + strlen(known), sizeof known - strlen(known), "%s%s", k ? ", " : "",
                     li.name);
        return DEM_FAIL(ctx, DEM_E_INPUT, "pair %s-%s: contact law '%s' unknown (known: %s)", an,
                        bn, p->law, known);
    }
    for (int k = 0; k < l->n_params; k++) {
        const dem_law_param *q = &l->params[k];
        if (!(p->law_param[k] >= q->min && p->law_param[k] <= q->max))
            return DEM_FAIL(ctx, DEM_E_INPUT, "pair %s-%s: %s %s = %g: must be in [%g, %g]", an,
                            bn, l->name, q->key, p->law_param[k], q->min, q->max);
    }
    *out = l;
    return DEM_OK;
}

int dem_pair_set(dem_ctx *ctx, int a, int b, const dem_pair *p)
{
    if (a < 0 || b < 0 || a >= ctx->nmat || b >= ctx->nmat)
        return DEM_FAIL(ctx, DEM_E_INPUT, "pair (%d, %d): no such materials", a, b);
    const char *an = ctx->mat[a].name, *bn = ctx->mat[b].name;
    if (!(p->restitution > 0.0 && p->restitution <= 1.0))
        return DEM_FAIL(ctx, DEM_E_INPUT, "pair %s-%s: restitution = %g: must be in (0, 1]", an,
                        bn, p->restitution);
    if (!(p->mu_s >= 0.0) || !isfinite(p->mu_s) || !(p->mu_r >= 0.0) || !isfinite(p->mu_r))
        return DEM_FAIL(ctx, DEM_E_INPUT, "pair %s-%s: friction must be finite and >= 0", an, bn);
    if (!(p->rolling_damping >= 0.0) || !isfinite(p->rolling_damping))
        return DEM_FAIL(ctx, DEM_E_INPUT, "pair %s-%s: rolling_damping must be >= 0", an, bn);
    const dem_rolling_model *roll = dem_rolling_by_name(p->rolling);
    if (!roll) {
        char known[256];
        dem_rolling_names(known, sizeof known);
        return DEM_FAIL(ctx, DEM_E_INPUT, "pair %s-%s: rolling model '%s' unknown (known: %s)",
                        an, bn, p->rolling, known);
    }
    const dem_contact_law *law = NULL;
    int lrc = pair_law(ctx, p, an, bn, &law);
    if (lrc) return lrc;
    const char *dmode = p->damping ? p->damping : "exact";
    double beta;
    int rc = dem_damping_beta(dmode, p->restitution, &beta);
    if (rc == DEM_E_INPUT)
        return DEM_FAIL(ctx, DEM_E_INPUT, "pair %s-%s: damping '%s' unknown (known: exact, tsuji)",
                        an, bn, dmode);
    if (rc)
        return DEM_FAIL(ctx, rc, "pair %s-%s: no damping gives restitution %g", an, bn,
                        p->restitution);
    const dem_material_rec *ma = &ctx->mat[a], *mb = &ctx->mat[b];
    dem_pair_rec r = {0};
    r.set = 1;
    r.in = *p;
    r.in.rolling = NULL;
    r.in.damping = NULL;
    r.roll = roll;
    r.damping_exact = !strcmp(dmode, "exact");
    /* 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j  (eq 2.3) */
    r.E_star = 1.0 / ((1 - ma->nu * ma->nu) / ma->E + (1 - mb->nu * mb->nu) / mb->E);
    /* 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j  (Mindlin; EDEM manual) */
    r.G_star = 1.0 / ((2 - ma->nu) / ma->G + (2 - mb->nu) / mb->G);
    r.beta = beta;
    r.mu_s = p->mu_s;
    r.mu_r = p->mu_r;
    r.eta_r = p->rolling_damping;
    r.law = law;
    r.in.law = NULL;
    for (int k = 0; k < law->n_params; k++) r.law_par[k] = p->law_param[k];
    char why[256] = "";
    if (law->check && law->check(&r, why, sizeof why))
        return DEM_FAIL(ctx, DEM_E_INPUT, "pair %s-%s: %s: %s", an, bn, law->name, why);
    *dem_pair_of(ctx, a, b) = r;
    *dem_pair_of(ctx, b, a) = r;
    return DEM_OK;
}
