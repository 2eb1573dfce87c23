/* The book's paint test (book ch. 12: steel grit GH50 at 1.97 m/s, three-layer paint):
 * the front edge and the front inner surface of a scooping bucket wear most. Here: `elevsim
 * run examples/wear-scooping-1.97.yaml --settle 0.3 --duration 1.0` (2963 ABS spheres of
 * 4.5 mm, the bed as deep as the 10 000-sphere boot of ch. 11; about 9 buckets through the
 * boot; ~30 s CPU, ~100 s wall on the shared machine), then the region table of the bucket
 * wear map (cpl/wear_map.h), sliding work per unit area, summed over the 18 buckets.
 *
 * The case has the belt as a DEM surface on the legs and under each bucket's plate: without it
 * spheres trapped in the wedge between a plate and the boot drum rattle there, pinched, and
 * take over the account.
 *
 * Claims (the run is deterministic: one thread, seed 1):
 *  - the lip (front edge) has the largest sliding work per area of all regions;
 *  - lip and front inner surface together have more sliding work per area than any other
 *    exposed region (back inside, front outside, floor, underside, sides);
 *  - an energy bound from outside the wear account: the buckets' sliding work is at most what
 *    the DEM dissipated in the run (the summary's energy balance, dissipated_dem).
 * The outside of the rear wall (belt_side) is left out of the second claim and printed: in the
 * machine it is bolted to the belt and cannot wear (docs/analyses.md, Wear). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

#include <cpl/wear_map.h>

int main(void)
{
    const char *src = getenv("ELEVSIM_SOURCE_DIR"), *bin = getenv("ELEVSIM_BINARY_DIR");
    char cmd[8192];
    snprintf(cmd, sizeof cmd,
             "cd %s/examples && %s/elevsim run wear-scooping-1.97.yaml --settle 0.3 "
             "--duration 1.0 --out %s/tests/coupling/wear_scooping --quiet",
             src ? src : "../..", bin ? bin : "../..", bin ? bin : "../..");
    EXPECT_CODE(system(cmd), 0, "the scooping run");
    FILE *f = fopen("wear_scooping_wear_regions.csv", "r");
    EXPECT_TRUE(f != NULL, "region table");
    if (!f) return check_summary();
    double A[CPL_WEAR_N_REGIONS] = {0}, W[CPL_WEAR_N_REGIONS] = {0}, q[CPL_WEAR_N_REGIONS];
    char line[1024];
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        char name[64];
        double a, w, share, wpa;
        if (sscanf(line, "%63[^,],%lf,%lf,%lf,%lf", name, &a, &w, &share, &wpa) != 5) continue;
        for (int r = 0; r < CPL_WEAR_N_REGIONS; r++)
            if (!strcmp(name, cpl_wear_region_name(r))) {
                A[r] = a, W[r] = w, q[r] = wpa, n++;
                printf("%-13s area %.3e m^2  work %.4e J  share %.3f  %.3f J/m^2 per bucket\n",
                       name, a, w, share, wpa);
            }
    }
    fclose(f);
    EXPECT_CODE(n, CPL_WEAR_N_REGIONS, "every region in the table");
    int top = 0;
    for (int r = 1; r < CPL_WEAR_N_REGIONS; r++)
        if (q[r] > q[top]) top = r;
    printf("largest per area: %s\n", cpl_wear_region_name(top));
    EXPECT_CODE(top, CPL_WEAR_LIP, "the lip wears most per area");
    /* lip + front inner together, per area (the table's intensity is per bucket: W / (18 A)) */
    int big = 0; /* the bucket count from the region with the most work: W = nb q A */
    for (int r = 1; r < CPL_WEAR_N_REGIONS; r++)
        if (W[r] > W[big]) big = r;
    const double nb = W[big] > 0 ? W[big] / (q[big] * A[big]) : 1;
    const double qf = (W[CPL_WEAR_LIP] + W[CPL_WEAR_FRONT_INNER]) /
                      (nb * (A[CPL_WEAR_LIP] + A[CPL_WEAR_FRONT_INNER]));
    double qo = 0;
    int other = -1;
    for (int r = 0; r < CPL_WEAR_N_REGIONS; r++) {
        if (r == CPL_WEAR_LIP || r == CPL_WEAR_FRONT_INNER || r == CPL_WEAR_BELT_SIDE) continue;
        if (q[r] > qo) qo = q[r], other = r;
    }
    printf("lip + front inner %.3f J/m^2; next exposed region %s %.3f J/m^2 (ratio %.2f); "
           "belt side (covered in the machine) %.3f J/m^2\n", qf, cpl_wear_region_name(other),
           qo, qo > 0 ? qf / qo : 0, q[CPL_WEAR_BELT_SIDE]);
    EXPECT_TRUE(qf > qo, "lip + front inner wear most per area of the exposed surfaces");
    double Wsum = 0, Ddem = -1;
    for (int r = 0; r < CPL_WEAR_N_REGIONS; r++) Wsum += W[r];
    FILE *js = fopen("wear_scooping_summary.json", "r");
    if (js) {
        static char buf[1 << 20];
        const size_t nr = fread(buf, 1, sizeof buf - 1, js);
        buf[nr] = 0;
        fclose(js);
        const char *k = strstr(buf, "\"dissipated_dem\":");
        if (k) Ddem = strtod(k + strlen("\"dissipated_dem\":"), NULL);
    }
    printf("buckets' sliding work %.4f J, DEM dissipation (energy balance) %.4f J\n", Wsum, Ddem);
    EXPECT_TRUE(Ddem > 0 && Wsum <= Ddem, "sliding work within the DEM's dissipation");
    return check_summary();
}
