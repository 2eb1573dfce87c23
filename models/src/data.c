/* The data directory (mdl/data.h). */
#include <mdl/data.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef ELEVSIM_MODELS_DIR
#define ELEVSIM_MODELS_DIR "models/data"
#endif
#ifndef ELEVSIM_INSTALL_DATA_DIR
#define ELEVSIM_INSTALL_DATA_DIR "/usr/local/share/elevsim"
#endif

static char set_dir[4096];

int mdl_data_dir_is_valid(const char *dir)
{
    char p[4200];
    if (!dir || !*dir || (size_t)snprintf(p, sizeof p, "%s/materials.yaml", dir) >= sizeof p)
        return 0;
    FILE *f = fopen(p, "r");
    if (!f) return 0;
    fclose(f);
    return 1;
}

int mdl_data_set_dir(const char *dir)
{
    if (!dir) dir = "";
    size_t n = strlen(dir);
    if (n >= sizeof set_dir) return MDL_E_INPUT;
    memcpy(set_dir, dir, n + 1);
    while (n > 1 && set_dir[n - 1] == '/') set_dir[--n] = '\0';
    return MDL_OK;
}

const char *mdl_data_dir(void)
{
    const char *e = getenv("ELEVSIM_DATA");
    if (e && *e) return e;
    if (*set_dir) return set_dir;
    /* a build tree reads the sources' copy, so an edit there needs no install */
    if (mdl_data_dir_is_valid(ELEVSIM_MODELS_DIR)) return ELEVSIM_MODELS_DIR;
    return ELEVSIM_INSTALL_DATA_DIR;
}
