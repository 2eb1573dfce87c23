/* mdl/machine.h: machine files -> drive-train parameters (docs/machine-format.md).
 *
 * A machine file is YAML with sections drums, belt, buckets, takeup, motor, gearbox, vfd and an
 * optional numerics section; every key carries its unit. Unknown keys are rejected with file,
 * line and key. Each parameter also has a flat name with its unit (`takeup_force_N`,
 * `belt_EA_N`, `gear_efficiency`), used for overrides from case files and recordings.
 *
 * An optional `effects:` section switches effects of the drive's effect library on
 * (drive/effect.h), each by its type name with its parameters by key (unit in the key); keys not
 * given keep the type's default:
 *     effects:
 *       bearing_friction: {friction_coefficient: 0.03, viscous_N_m_s: 0.005}
 *       air_drag: {}
 * `elevsim calibrate` writes its fitted effects there. drive_params has no room for effects, so
 * they are read into an mdl_machine_effects value and applied to a drive_ctx with
 * mdl_machine_effects_apply. */
#ifndef ELEVSIM_MDL_MACHINE_H
#define ELEVSIM_MDL_MACHINE_H

#include <stddef.h>
#include <drive/effect.h>
#include <drive/params.h>
#include <mdl/cfg.h>
#include <mdl/ctx.h>
#include <mdl/motor.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Resolve a machine given by name (`validation-elevator`, looked up as <name>.yaml in the data
 * directory, mdl/data.h) or by path (contains '/' or ends in .yaml) into buf. MDL_OK or
 * MDL_E_INPUT naming the machine. */
int mdl_machine_path(mdl_ctx *ctx, const char *name_or_path, char *buf, size_t len);
/* As mdl_machine_path for a machine named in the file at case_path: a relative path is taken
 * from the case file's directory when a file is there (else as given, from the working
 * directory). */
int mdl_machine_path_from(mdl_ctx *ctx, const char *case_path, const char *name_or_path,
                          char *buf, size_t len);

/* Read the machine file at path into *out (drive_params_default first, then the file). Range
 * errors and unknown keys give MDL_E_INPUT with file:line: key. */
int mdl_machine_load(mdl_ctx *ctx, const char *path, drive_params *out);


/* The motor's nameplate in the machine file's `motor:` section (mdl/motor.h; the catalogue
 * values starting_current_ratio, iron_loss_fraction, stator_leakage_share default to 6, 0.25,
 * 0.4). *declared: 1 when the file gives the equivalent circuit itself (then the nameplate keys
 * are optional), 0 when the circuit is to be estimated (then they are required). */
int mdl_machine_read_nameplate(mdl_ctx *ctx, mdl_node *root, mdl_nameplate *np, int *declared);

/* Read the machine from an already opened map node (e.g. a `machine:` section of a case). */
int mdl_machine_read(mdl_ctx *ctx, mdl_node *root, drive_params *out);

/* Override one parameter by its flat name (`takeup_force_N`) with value; `where` ("file:line")
 * is used in messages. MDL_E_INPUT for an unknown name (listing a few known ones) or a value out
 * of range. */
int mdl_machine_override(mdl_ctx *ctx, drive_params *p, const char *name, double value,
                         const char *where);

/* The value of a parameter by its flat name. MDL_OK, or MDL_E_INPUT for an unknown name. */
int mdl_machine_param_get(const drive_params *p, const char *flat, double *out);

/* The flat names (mdl_machine_override's) of the numbers of the machine file at path whose line
 * carries the mark [assumed] in its comment, in file order: the inputs a design's uncertainty
 * varies (properties of the parts; the geometry, the limits, the numerics and the parametric
 * bucket's shape left out). Returns the count (at most
 * max), or MDL_E_IO when the file cannot be read. */
int mdl_machine_assumed(mdl_ctx *ctx, const char *path, char names[][64], int max);

/* Effects of a machine file, in file order. par holds every key of the type (the file's value
 * or the type's default), indexed as type->params. */
#define MDL_MACHINE_MAX_EFFECTS 16
typedef struct {
    int n;
    const drive_effect_type *type[MDL_MACHINE_MAX_EFFECTS];
    double par[MDL_MACHINE_MAX_EFFECTS][DRIVE_EFFECT_MAX_PARAMS];
    int line[MDL_MACHINE_MAX_EFFECTS]; /* source line of each effect (0: not from a file) */
} mdl_machine_effects;

/* Read the `effects:` section of the machine map root into *out (out->n = 0 when there is
 * none). MDL_E_INPUT with file:line and key for: an effect name not in the library (listing
 * the known ones), a parameter the type does not have (listing its keys), a key with the right
 * quantity but another unit suffix (`viscous_N_m` for `viscous_N_m_s`: names the expected
 * key), a value that is not a number or is outside the type's range, more than
 * MDL_MACHINE_MAX_EFFECTS effects. mdl_machine_read calls this too, so a machine file with a bad
 * effects section does not load at all. */
int mdl_machine_read_effects(mdl_ctx *ctx, mdl_node *root, mdl_machine_effects *out);

/* Open the machine file at path and read its effects (mdl_machine_read_effects). */
int mdl_machine_load_effects(mdl_ctx *ctx, const char *path, mdl_machine_effects *out);

/* Switch the effects of e on in d and set every parameter (drive_set_effect,
 * drive_set_effect_param). e may be NULL or empty (nothing to do). MDL_OK, or MDL_E_INPUT with
 * the drive's message. */
int mdl_machine_effects_apply(mdl_ctx *ctx, const mdl_machine_effects *e, drive_ctx *d);

/* Number of overridable parameters and the flat name of the i-th (for docs and `--help`). */
size_t mdl_machine_n_keys(void);
const char *mdl_machine_key(size_t i);

#ifdef __cplusplus
}
#endif
#endif
