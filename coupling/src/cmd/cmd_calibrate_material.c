/* elevsim calibrate-material [-o OUT.yaml] [-q] LAB.yaml: fit DEM material parameters (e, mu_s,
 * mu_r per wall material; the particles' mu_s, mu_r from repose + bulk density; G if asked) to
 * measured lab values by running the virtual lab tests (models/include/mdl/labtest.h,
 * docs/material-calibration.md). Prints the fit (value, standard deviation, measured value,
 * virtual value at the fit, normalised residual) and writes the fitted materials as a
 * materials-1 file that DEM cases load with `materials_file:`. Exit 0 on success, 1 on an
 * error (message names file, line and key), 2 on a usage error. */
#include "cmd.h"

#include <stdio.h>
#include <string.h>

#include <mdl/ctx.h>
#include <mdl/labtest.h>

/* On stdout for --help, on stderr after a usage error; returns 2. */
static int usage(FILE *f)
{
    fprintf(f,
            "usage: elevsim calibrate-material [-o|--out OUT.yaml] [-q] LAB.yaml [--help] [--version]\n"
            "  LAB.yaml      measured lab values (format lab-values-1, docs/material-calibration.md)\n"
            "  -o OUT.yaml   fitted materials file (default: fitted-materials.yaml)\n"
            "  -q            no progress lines on stderr\n");
    return 2;
}

static void on_progress(const char *line, void *user)
{
    (void)user;
    fprintf(stderr, "%s\n", line);
}

int cmd_calibrate_material(int argc, char **argv)
{
    const char *out = "fitted-materials.yaml", *in = NULL;
    int quiet = 0;
    for (int i = 1; i < argc; i++) {
        if ((!strcmp(argv[i], "-o") || !strcmp(argv[i], "--out")) && i + 1 < argc) out = argv[++i];
        else if (!strcmp(argv[i], "-q")) quiet = 1;
        else if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] == '-' || in) return usage(stderr);
        else in = argv[i];
    }
    if (!in) return usage(stderr);
    mdl_ctx *m = NULL;
    if (mdl_ctx_create(&m)) {
        fprintf(stderr, "elevsim calibrate-material: out of memory\n");
        return 1;
    }
    mdl_labfit *f = NULL;
    double t0 = cmd_wall_s();
    int rc = mdl_labfit_open(m, in, &f);
    if (!rc && !quiet) rc = mdl_labfit_set_progress(f, on_progress, NULL);
    if (!rc) rc = mdl_labfit_eval(m, f);
    if (!rc) {
        printf("calibrate-material %s (%.1f s wall)\n", in, cmd_wall_s() - t0);
        printf("%-16s %-16s %-18s %12s %10s   %-20s %12s %10s %12s %8s %5s\n", "material",
               "with", "parameter", "value", "sd", "measured", "mean", "sd", "virtual",
               "resid", "runs");
        for (size_t i = 0; i < mdl_labfit_get_count(f); i++) {
            mdl_labfit_param p;
            mdl_labfit_get_param(f, i, &p);
            printf("%-16s %-16s %-18s %12.6g %10.3g   %-20s %12.6g %10.3g %12.6g %8.3f %5d\n",
                   p.material_a, p.material_b ? p.material_b : "-", p.name, p.value, p.sd,
                   p.measured, p.meas, p.meas_sd, p.virt, p.residual, p.runs);
        }
        /* the particle pair: the bootstrap's interval beside the Jacobian's sd */
        for (size_t i = 0; i < mdl_labfit_get_count(f); i++) {
            mdl_labfit_param p;
            mdl_labfit_get_param(f, i, &p);
            if (p.ci95_lo == p.ci95_lo) /* not NaN */
                printf("  %s-%s %s: bootstrap over the seeds: sd %.3g, 95 %% interval "
                       "[%.6g, %.6g]\n", p.material_a, p.material_b ? p.material_b : "-",
                       p.name, p.sd_bootstrap, p.ci95_lo, p.ci95_hi);
        }
        mdl_labfit_pp_model pm;
        if (!mdl_labfit_get_pp_model(f, &pm))
            printf("  pours: repose %.2f deg %+.2f deg per unit mu_s (se %.2f) %+.2f per unit mu_r "
                   "(se %.2f), one pour's scatter %.2f deg; bulk %.1f kg/m3 %+.1f (se %.1f) "
                   "%+.1f (se %.1f), scatter %.1f kg/m3; %d designs x 5 points x %d seeds = %d "
                   "pours of each test\n", pm.repose_rad * 57.29577951308232,
                   pm.d_repose_d_mus * 57.29577951308232, pm.d_repose_sd[0] * 57.29577951308232,
                   pm.d_repose_d_mur * 57.29577951308232, pm.d_repose_sd[1] * 57.29577951308232,
                   pm.repose_scatter_rad * 57.29577951308232, pm.bulk_kg_m3, pm.d_bulk_d_mus,
                   pm.d_bulk_sd[0], pm.d_bulk_d_mur, pm.d_bulk_sd[1], pm.bulk_scatter_kg_m3,
                   pm.n_designs, pm.n_seeds, pm.n_pours);
        rc = mdl_labfit_write_materials(m, f, out);
        if (!rc) printf("fitted materials in %s\n", out);
    }
    if (rc) fprintf(stderr, "elevsim calibrate-material: %s\n", mdl_ctx_errmsg(m));
    mdl_labfit_close(&f);
    mdl_ctx_free(&m);
    return rc ? 1 : 0;
}
