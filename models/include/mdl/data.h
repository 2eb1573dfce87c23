/* mdl/data.h: where the shipped data files (materials.yaml, the machines such as
 * validation-elevator.yaml) are found. In order:
 *   1. the environment variable ELEVSIM_DATA, when set and not empty;
 *   2. the directory given to mdl_data_set_dir (the `elevsim` command passes
 *      <its directory>/../share/elevsim when that holds the data, so an installed tree can be
 *      moved as a whole);
 *   3. the source tree's models/data, when it exists (a build tree);
 *   4. the installation's share/elevsim as configured at build time.
 * The choice is process-wide: set it before the threads that read cases start. */
#ifndef ELEVSIM_MDL_DATA_H
#define ELEVSIM_MDL_DATA_H

#include <mdl/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The data directory (no trailing '/'): never NULL, valid until the next mdl_data_set_dir. */
const char *mdl_data_dir(void);
/* Use dir as the data directory below ELEVSIM_DATA (copied; NULL or "" clears it). MDL_OK, or
 * MDL_E_INPUT for a path longer than 4095 bytes. */
int mdl_data_set_dir(const char *dir);
/* Whether dir holds the shipped data (dir/materials.yaml is readable): 1 or 0. */
int mdl_data_dir_is_valid(const char *dir);

#ifdef __cplusplus
}
#endif
#endif
