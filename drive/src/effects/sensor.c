/* Sensor offset and gain on the measured channels (power meter, current clamp, tachometer):
 * measured = gain x true + offset. Changes no physics, only drive_outputs' *_meas fields. */
#include <drive/effect.h>

static void sense(const double *p, drive_outputs *o)
{
    o->power_meas_W = p[0] * o->power_W + p[1];
    o->current_meas_A = p[2] * o->current_A + p[3];
    o->drum_speed_meas_rpm = p[4] * o->drum_speed_meas_rpm;
}

const drive_effect_type drive_effect_sensor = {
    "sensor", "offset and gain of power, current and drum-speed readings",
    "measurement model y = k x + b (linear sensor calibration)", 5,
    {{"power_gain", 1, 0.5, 2, "power meter gain (dimensionless)"},
     {"power_offset_W", 0, -100, 100, "power meter offset"},
     {"current_gain", 1, 0.5, 2, "current clamp gain (dimensionless)"},
     {"current_offset_A", 0, -5, 5, "current clamp offset"},
     {"speed_gain", 1, 0.5, 2, "tachometer gain (dimensionless)"}},
    NULL, sense, NULL};
