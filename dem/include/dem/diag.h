/* dem/diag.h: contact and lost-particle diagnostics of a DEM run with machine parts.
 *
 * What a specialist asks first when an energy account does not close or particles vanish:
 * which particles left the domain, when, from where, how fast, and which part they touched
 * last; how deep the deepest contacts were (overlap / radius, sphere-part and sphere-sphere);
 * and whether a sphere's centre got behind a sheet part (a zero-thickness mesh: a bucket, a
 * trough), which a contact model that pushes a sphere away from its nearest point on either
 * side would turn into a sphere shot through the sheet.
 *
 * The sphere-part figures are gathered in every step at no measurable cost. The lost-particle
 * record and the sphere-sphere overlap need a call around each step (the DEM does not call
 * them itself):
 *
 *     dem_diag_enable(ctx, 1);
 *     for (...) { dem_diag_before_step(ctx); dem_ctx_step(ctx, 1); dem_diag_after_step(ctx); }
 *
 * dem_diag_before_step lists the particles that could leave the domain in the coming step
 * (position within 2 |v| dt + 2 r of the domain box, a few per step), keeping their position
 * and velocity; dem_diag_after_step records those that were removed, and scans the touching
 * particle pairs of the neighbour list for the deepest overlap (one square root per contact,
 * about the cost of dem_elastic_energy). Not thread-safe, like the ctx. */
#ifndef ELEVSIM_DEM_DIAG_H
#define ELEVSIM_DEM_DIAG_H

#include <stddef.h>
#include <stdint.h>

#include <dem/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One particle removed on leaving the domain. */
typedef struct {
    int64_t id;
    double t_s;             /* time of the step it left in (end of the step) */
    double pos_m[3];        /* its last position inside the domain (start of that step) */
    double vel_m_s[3];      /* and its velocity then */
    int last_part;          /* the last part it touched (-1: none since dem_diag_enable) */
    double last_part_t_s;   /* when it last touched that part */
} dem_diag_loss;

/* The deepest contacts and the sheet crossings since dem_diag_enable / dem_diag_reset. */
typedef struct {
    double part_overlap_R;  /* largest overlap / sphere radius of a sphere-part contact */
    double part_t_s;        /* when */
    int64_t part_id;        /* which sphere */
    int part;               /* which part */
    double part_pos_m[3];   /* contact point */
    double pair_overlap_R;  /* largest overlap / smaller radius of a sphere-sphere contact */
    double pair_t_s;
    int64_t pair_id[2];
    double pair_pos_m[3];   /* midpoint of the two centres */
    /* sheet parts (meshes): contact-steps with a sphere centre behind the side the contact
     * began on (dem_part_set_sheet_side); with the side kept this is the depth of a squeeze,
     * without it each one is a normal that flipped (a crossing) */
    long behind_steps;
    double behind_first_t_s;   /* first such step */
    int64_t behind_first_id;
    int behind_first_part;
    double behind_first_pos_m[3];
    /* elastic energy held in the contacts at the last evaluation (where it sits): sphere-sphere
     * (dem_diag_after_step), sphere-part, the part holding most and how much */
    double pair_elastic_J, part_elastic_J, part_elastic_max_J;
    int part_elastic_max_part;
} dem_diag_contacts;

/* Turn the diagnostics on (1) or off (0). Turning them on resets the record and sizes the
 * per-particle arrays; DEM_E_NOMEM. The sphere-part figures are gathered only while on. */
int dem_diag_enable(dem_ctx *ctx, int on);
/* Zero the record (losses, deepest contacts, crossings), keep the last-touch table. */
int dem_diag_reset(dem_ctx *ctx);
/* Before a single dem_ctx_step: note the particles that may leave the domain in it. No-op
 * when off or without a domain box. DEM_E_NOMEM. */
int dem_diag_before_step(dem_ctx *ctx);
/* After that step: record the particles removed in it (those noted before; one that left
 * unnoticed, which needs a speed beyond the estimate, is recorded with id -1 and NAN
 * position), and the deepest sphere-sphere overlap. DEM_E_NOMEM. */
int dem_diag_after_step(dem_ctx *ctx);
/* The deepest contacts and crossings so far. */
int dem_diag_get_contacts(const dem_ctx *ctx, dem_diag_contacts *out);
/* The particles lost so far, in the order they left: *n of them at *list (owned by the ctx,
 * valid until the next call of a dem_diag_ function). */
int dem_diag_get_losses(const dem_ctx *ctx, const dem_diag_loss **list, size_t *n);

/* The record as bytes, for a checkpoint of a run that uses the diagnostics (cpl/checkpoint.h):
 * the deepest contacts, the losses, the last-touch table. *buf is malloc'd (free it). A ctx
 * without parts or with the diagnostics off packs an empty record. DEM_E_NOMEM. */
int dem_diag_pack(const dem_ctx *ctx, void **buf, size_t *n);
/* Replace the record by a packed one (after dem_diag_enable and dem_io_restart_read of the
 * same run). DEM_E_INPUT: not a packed record of this build, or its sizes do not add up. */
int dem_diag_unpack(dem_ctx *ctx, const void *buf, size_t n);

#ifdef __cplusplus
}
#endif
#endif
