/* pair_law.h: a material pair's contact law in the pair YAML (the case's `interactions` and
 * the materials files): `contact_law` by name and the law's own keys, from the law's table
 * (dem_contact_law_find), so that a new law needs no reader code. Private to models/src. */
#ifndef ELEVSIM_MDL_PAIR_LAW_H
#define ELEVSIM_MDL_PAIR_LAW_H

#include <stdio.h>

#include <dem/material.h>
#include <mdl/cfg.h>

/* Set p->law and p->law_param from the map `it` (what: its name in messages). */
int mdl_pair_law_read(mdl_ctx *m, mdl_node *it, const char *what, dem_pair *p);
/* Write p's law and its parameters as keys of a pair map (indent: the keys' indent); nothing
 * for the default law. */
void mdl_pair_law_write(FILE *o, const char *indent, const dem_pair *p);

#endif
