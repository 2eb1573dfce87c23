/* The gearbox's loss torque (drive/effect.h: drive_gear_loss), shared by the drive's
 * right-hand side (model.c) and the calibration replay (models/src/calibrate/qs_model.c). */
#include <drive/effect.h>

#include <math.h>

double drive_gear_loss(double eta, double A_N_m, double wm_rad_s, double L0_N_m)
{
    const double eps = 1e-4; /* N m: rounds |A| at 0 so the Newton iteration stays smooth */
    double Am = A_N_m - L0_N_m;
    double absA = sqrt(Am * Am + eps * eps) - eps;
    return ((1 - eta) * absA + L0_N_m) * tanh(wm_rad_s / 0.1);
}
