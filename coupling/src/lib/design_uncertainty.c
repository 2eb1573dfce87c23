/* design_uncertainty.c: how the design's answers move with the machine file's [assumed] inputs.
 * Local sensitivities, one input at a time: the duty run again with the input at (1 - rel) and
 * (1 + rel) of its value (rel: design.uncertainty.<name>, else design.uncertainty_rel), each over
 * one belt loop after the same settling as the duty run; the electric input and the capstan
 * take-up minimum recorded. The interval adds, per input, the larger of the two changes in
 * quadrature: independent inputs, each range read as one standard deviation (a linearised
 * first-order interval, not a sampled one; docs/sizing.md). */
#include "design_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mdl/duty.h>
#include <mdl/machine.h>

static const double DT = 0.01;

/* The duty run on parameters p over one loop after the settling: mean electric input and the
 * largest capstan force. */
static int quick_run(cpl_design *d, const drive_params *p, double *P, double *F)
{
    const double v = d->r.belt_speed_m_s, ts[1] = {0}, fs[1] = {d->f_Hz};
    const double t0 = d->r.window_t0_s, t1 = t0 + p->belt_length_m / v;
    drive_ctx *c = NULL;
    int rc = design_make_drive(d, p, 1, ts, fs, v, &c);
    double s = 0;
    long n = 0;
    *F = -INFINITY;
    for (long k = 1; !rc && k * DT <= t1 + 1e-9; k++) {
        rc = design_step(d, c, k * DT);
        if (rc || k * DT < t0 - 1e-9) continue;
        drive_outputs o;
        drive_get_outputs(c, &o);
        s += o.power_W, n++;
        *F = fmax(*F, design_capstan_force(p, &o));
    }
    drive_ctx_free(&c);
    *P = n ? s / n : NAN;
    return rc;
}

/* The input at the low (side 0) or high end of its range: an efficiency's loss 1 - eta varies
 * by the range (0.95 +/- 20 % is 0.94 .. 0.96; eta itself cannot pass 1). */
static double varied(const cpl_design_input *in, int side)
{
    const double s = side ? 1 + in->rel : 1 - in->rel;
    return strstr(in->name, "efficiency") ? 1 - (1 - in->value) / s : in->value * s;
}

static double input_rel(const cpl_design *d, const char *name)
{
    for (int i = 0; i < d->n_unc; i++)
        if (!strcmp(d->unc_name[i], name)) return d->unc_value[i];
    return d->unc_rel;
}

/* The inputs: the machine file's [assumed] numbers, then those design.uncertainty adds. */
static int inputs(cpl_design *d, char names[][64])
{
    int n = mdl_machine_assumed(d->m, d->machine_path, names, CPL_DESIGN_MAX_INPUTS);
    if (n < 0) n = 0;
    for (int i = 0; i < d->n_unc && n < CPL_DESIGN_MAX_INPUTS; i++) {
        int known = 0;
        for (int j = 0; j < n; j++) known |= !strcmp(names[j], d->unc_name[i]);
        if (!known) snprintf(names[n++], 64, "%s", d->unc_name[i]);
    }
    return n;
}

int design_uncertainty(cpl_design *d, void (*progress)(void *, const char *, double), void *user)
{
    cpl_design_result *r = &d->r;
    char names[CPL_DESIGN_MAX_INPUTS][64];
    const int n = d->unc_rel > 0 || d->n_unc ? inputs(d, names) : 0;
    double P0, F0, sP = 0, sF = 0;
    int rc = n ? quick_run(d, &d->dc.p, &P0, &F0) : 0;
    for (int i = 0; !rc && i < n; i++) {
        cpl_design_input *in = &r->input[r->n_inputs++];
        snprintf(in->name, sizeof in->name, "%s", names[i]);
        mdl_machine_param_get(&d->dc.p, names[i], &in->value);
        in->rel = input_rel(d, names[i]);
        double dP[2] = {NAN, NAN}, dF[2] = {NAN, NAN};
        for (int side = 0; !rc && side < 2; side++) {
            drive_params q = d->dc.p;
            double P, F;
            if (progress) progress(user, "uncertainty", 0.3 + 0.1 * (2 * i + side) / (2 * n));
            if (mdl_machine_override(d->m, &q, names[i], varied(in, side), "design.uncertainty"))
                continue; /* outside the key's range: that side is left out */
            rc = quick_run(d, &q, &P, &F);
            dP[side] = P - P0, dF[side] = F - F0;
        }
        in->dP_lo_W = dP[0], in->dP_hi_W = dP[1], in->dF_lo_N = dF[0], in->dF_hi_N = dF[1];
        const double mp = fmax(isnan(dP[0]) ? 0 : fabs(dP[0]), isnan(dP[1]) ? 0 : fabs(dP[1]));
        const double mf = fmax(isnan(dF[0]) ? 0 : fabs(dF[0]), isnan(dF[1]) ? 0 : fabs(dF[1]));
        sP += mp * mp, sF += mf * mf;
    }
    if (rc) return CPL_FAIL(&d->err, CPL_E_NOCONV, "uncertainty: %s", d->err.msg);
    r->power_lo_W = r->electric_W - sqrt(sP), r->power_hi_W = r->electric_W + sqrt(sP);
    r->capstan_lo_N = r->capstan_min_N - sqrt(sF), r->capstan_hi_N = r->capstan_min_N + sqrt(sF);
    return CPL_OK;
}
