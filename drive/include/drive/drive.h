/* drive/drive.h: umbrella header of the drive-train library (docs/style.md §5). */
#ifndef ELEVSIM_DRIVE_DRIVE_H
#define ELEVSIM_DRIVE_DRIVE_H

#include <drive/status.h>
#include <drive/params.h>
#include <drive/ctx.h>
#include <drive/motor.h>
#include <drive/effect.h>
#include <drive/takeup.h>
#include <drive/record.h>
#include <drive/load.h>
#include <drive/state.h>

#endif
